from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["tb_stage_sim", "tb_stage_sim.ros"], package_dir={"": "src"}))
