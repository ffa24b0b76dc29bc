"""Road inputs."""

from smoothride.roads.inputs import (
    Ramp,
    Road,
    SampledProfile,
    Sine,
    SquareBump,
    Step,
    profile_from_text,
    read_profile_csv,
)

__all__ = ["Ramp", "Road", "SampledProfile", "Sine", "SquareBump", "Step", "profile_from_text",
           "read_profile_csv"]
