"""Tello detection bridge: drone frames to aerial observations in the map frame."""
