"""A whole club: shaft + head, and loading it from YAML (DESIGN section 6)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import yaml

from golf_env.club.head import HeadSpec
from golf_env.club.properties import check_mapping, text_field
from golf_env.club.shaft import ShaftSpec
from golf_env.errors import ConfigError
from golf_env.files import read_yaml

_FIELDS = {"name", "description", "flex", "shaft", "head"}


@dataclass(frozen=True)
class ClubSpec:
    """A club: a ``ShaftSpec`` and a ``HeadSpec`` (SI), with a name and optional flex label."""

    name: str
    shaft: ShaftSpec
    head: HeadSpec
    description: str = ""
    flex: str = ""

    @property
    def mass(self) -> float:
        """Total club mass (kg), grip not included."""
        return self.shaft.mass() + self.head.mass

    @classmethod
    def from_dict(cls, d: dict, source: str = "<dict>") -> "ClubSpec":
        check_mapping(d, _FIELDS, source, None, "club fields ('name', 'shaft', 'head', ...)")
        for k in ("shaft", "head"):
            if k not in d:
                raise ConfigError("is required", source, k)
        name = d.get("name", Path(source).stem if source and not source.startswith("<") else "club")
        return cls(name=text_field(name, source, "name"), shaft=ShaftSpec.from_dict(d["shaft"], source),
                   head=HeadSpec.from_dict(d["head"], source), description=text_field(d.get("description", ""), source, "description", long=True),
                   flex=text_field(d.get("flex", ""), source, "flex"))

    @property
    def handedness(self) -> str:
        return self.head.handedness

    def for_hand(self, hand: str) -> "ClubSpec":
        """This club if it is ``hand``-ed ("right" or "left"), else its mirror image."""
        return self if self.head.handedness == hand else self.mirrored()

    def mirrored(self) -> "ClubSpec":
        """The same club for the other hand: mirrored head, spine angle reflected."""
        suffix = "-LH" if self.head.handedness == "right" else ""
        name = self.name[:-3] if self.name.endswith("-LH") and not suffix else self.name + suffix
        return replace(self, name=name, head=self.head.mirrored(),
                       shaft=replace(self.shaft, spine_angle_deg=-self.shaft.spine_angle_deg))

    def to_dict(self) -> dict:
        return {"name": self.name, "description": self.description, "flex": self.flex,
                "shaft": self.shaft.to_dict(), "head": self.head.to_dict()}

    def to_yaml(self, path) -> None:
        Path(path).write_text(yaml.safe_dump(self.to_dict(), sort_keys=False))


def load_club_yaml(path) -> ClubSpec:
    """Read and validate a club YAML file (errors name the file and the field)."""
    return ClubSpec.from_dict(read_yaml(path, "a club"), str(path))
