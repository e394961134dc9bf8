"""Shared pydantic machinery: strict models (unknown keys refused) and finite number types."""

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

#: A finite float (NaN and ±inf refused).
Finite = Annotated[float, Field(allow_inf_nan=False)]
#: A finite float > 0.
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
#: A finite float >= 0.
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
#: A probability in [0, 1).
Probability = Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)]


class StrictModel(BaseModel):
    """Base of every parameter section: unknown keys and wrong types are errors."""

    # strict: a TOML "30" or true is refused for a number, not converted (ints still pass as
    # floats).
    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False,
                              strict=True)
