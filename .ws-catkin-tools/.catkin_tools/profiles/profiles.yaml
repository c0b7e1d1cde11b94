active: default
