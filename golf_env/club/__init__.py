"""What a club is: shaft and head specifications, YAML loading and the built-in catalogue."""

from golf_env.club.head import HeadSpec, address_rotation
from golf_env.club.properties import Property
from golf_env.club.shaft import ShaftSpec
from golf_env.club.catalog import get_club, list_clubs, load_club
from golf_env.club.spec import ClubSpec, load_club_yaml

__all__ = ["Property", "ShaftSpec", "HeadSpec", "ClubSpec", "load_club", "load_club_yaml", "address_rotation",
           "get_club", "list_clubs"]
