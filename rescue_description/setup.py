# catkin_python_setup() reads this: the rescue_description Python package from src/.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["rescue_description"], package_dir={"": "src"}))
