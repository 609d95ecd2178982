"""The flag generator, for the commands: it lives in `cpgwalk.settings_flags`, where the
analysis modules (library code, below `cli/`) generate their flags too."""
from __future__ import annotations

from ..settings_flags import (GIVEN, add_settings_flags, alias_note, apply_defaults, as_typed,  # noqa: F401
                              flag_name, given_settings, seed_type, settings_from_args, typed_flag)
