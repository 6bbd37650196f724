"""The HTML report's captions (workflow/report/*.rst) render without a docutils message: a
message is printed into the report itself, under the figure it describes."""

from __future__ import annotations

from pathlib import Path

import jinja2
import pytest
from docutils.core import publish_parts

from swarmmap.config import load_config

ROOT = Path(__file__).resolve().parents[1]
CAPTIONS = sorted((ROOT / "workflow" / "report").glob("*.rst"))
PROFILES = ["config/smoke.yaml", "config/config.yaml", "config/paper.yaml"]


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("caption", CAPTIONS, ids=lambda p: p.name)
def test_every_caption_renders_cleanly_for_every_profile(caption, profile):
    """As Snakemake's report renders a caption: Jinja with the profile's config, then
    docutils; a warning or an error (an undefined substitution such as ``|x|``, a broken
    table, an unknown link target) fails."""
    config = load_config(ROOT / profile)
    text = (
        jinja2.Environment().from_string(caption.read_text()).render(snakemake={"config": config})
    )
    publish_parts(text, writer="html", settings_overrides={"halt_level": 2, "report_level": 5})
