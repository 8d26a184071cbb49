from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["tb_common", "tb_common.ros"], package_dir={"": "src"}))
