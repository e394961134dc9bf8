"""The one exception family of flexbiped. The CLI turns these into exit status 2 and one line."""


class FlexbipedError(Exception):
    """Base class of every error flexbiped raises on purpose."""


class ConfigError(FlexbipedError):
    """A parameter, TOML file or command-line value is unknown, malformed or impossible."""
