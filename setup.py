"""Package discovery only; everything else is in pyproject.toml.

Every folder of ``navchat/`` is found (no hand list that could drop a new
one from the wheel), plus ``navchat.models``: the trained weights, which stay
at the repository root (``models/``, beside their card).
"""

from setuptools import find_packages, setup

setup(
    packages=[*find_packages(include=["navchat", "navchat.*"]), "navchat.models"],
    package_dir={"navchat.models": "models"},
)
