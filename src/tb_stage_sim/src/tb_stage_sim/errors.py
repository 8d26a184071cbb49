"""Errors raised for bad simulator input; each message names the file or field, the expected and the received value.
(Configuration errors are tb_common.config.ConfigError, shared by every package.)"""


class WorldError(ValueError):
    """A world file is missing, malformed or describes impossible geometry."""
