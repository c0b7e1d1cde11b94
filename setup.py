"""Python modules of the adm package (catkin_python_setup)."""
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=["adm_drone", "adm_hiwonder", "adm_llm", "adm_messages", "adm_sim"],
    package_dir={"adm_drone": "adm_drone_bridge/adm_drone",
                 "adm_hiwonder": "adm_manipulation/adm_hiwonder", "adm_llm": "adm_planner/adm_llm",
                 "adm_messages": "adm_msgs/adm_messages",
                 "adm_sim": "sim/adm_sim"},
))
