"""The studies, one module (or package) each, every one a command of ``python -m experiments``."""
