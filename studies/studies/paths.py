"""Where the repository's files are: the package lives in <repo>/studies/studies/ (editable
install), the cases in <repo>/cases/, the study definitions and committed results in
<repo>/studies/."""

from __future__ import annotations

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
CASES = REPO / "cases"
DEFAULT_CONFIG = REPO / "studies" / "ensemble_studies.toml"
RESULTS = REPO / "studies" / "results"
RUNS = REPO / "runs" / "ensemble"
FIGURES = REPO / "docs" / "figures"


FROZEN_ROOT = "<frozen-root>"  # how results name the --frozen-root folder
OUTSIDE = "<outside-repo>"  # how results name any other folder of the machine
# an absolute path of the machine (the roots where work folders live), up to a delimiter
_MACHINE_PATH = re.compile(
    r"(?<![\w<>.~-])/(?:tmp|work|root|home|var|mnt|scratch|opt|srv)(?:/[^\s\"',;:()]*)?"
)


def portable(text: str, frozen_root: Path | None = None) -> str:
    """A path or a command word as committed results name it: the repository's paths relative
    to it, the frozen trees and binaries under `frozen_root` as <frozen-root>/study-<sha>/...
    and <frozen-root>/bin/liggghts-<sha> (the commit names them, member.json has the binary's
    sha256), the repository itself as ".", and any other absolute path as
    <outside-repo>/<its last name>, so that no result names a folder of the machine
    that made it."""
    if frozen_root is not None:
        text = text.replace(f"{Path(frozen_root).resolve()}/", f"{FROZEN_ROOT}/")
    inside = re.compile(re.escape(str(REPO)) + r"(?![\w.-])/?")
    text = inside.sub(lambda m: "" if m[0].endswith("/") else ".", text)
    return _MACHINE_PATH.sub(lambda m: f"{OUTSIDE}/{m[0].rstrip('/').rsplit('/', 1)[-1]}", text)
