"""Shared pydantic machinery: strict models (unknown keys refused), finite number types, and
reading a TOML file with one-line errors."""

import tomllib
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field

#: A finite float (NaN and ±inf refused).
Finite = Annotated[float, Field(allow_inf_nan=False)]
#: A finite float > 0.
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
#: A finite float >= 0.
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
#: A probability in [0, 1].
Probability = Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)]


class StrictModel(BaseModel):
    """Base of every parameter section: unknown keys and wrong types are errors."""

    # strict: a TOML "30" or true is refused for a number, not converted (ints still pass as
    # floats).
    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False,
                              strict=True)


def read_toml(path: str | Path, what: str) -> dict[str, Any]:
    """The TOML file at ``path`` as a dict; ``what`` names the file in errors ("config").

    Raises:
        ConfigError: missing, malformed or not UTF-8 (one line naming the file).
    """
    from flexbiped.errors import ConfigError

    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{what} file not found: {str(p)!r}")
    try:
        # bytes, not read_text: universal newlines would turn a lone CR (invalid TOML) into LF
        return tomllib.loads(p.read_bytes().decode("utf-8"))
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"malformed TOML in {str(p)!r}: {err}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{what} file {str(p)!r} is not UTF-8 text") from None
