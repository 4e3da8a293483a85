# catkin_python_setup() reads this: the rescue_launch Python package (the bring-up check) from src/.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["rescue_launch"], package_dir={"": "src"}))
