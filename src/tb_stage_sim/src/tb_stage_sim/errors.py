"""Errors raised for bad user input; each message names the file or field, the expected and the received value."""


class WorldError(ValueError):
    """A world file is missing, malformed or describes impossible geometry."""


class ConfigError(ValueError):
    """A simulator configuration value is missing or out of range."""
