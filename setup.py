"""Python modules of the adm package (catkin_python_setup)."""
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["adm_llm"], package_dir={"": "adm_planner"}))
