"""The packing archive committed with the repository: which packings are still valid.

* :mod:`.source`: the normalised engine source and library versions (key parts a, b);
* :mod:`.store`: the one naming rule and key recipe of every study's packings;
* :mod:`.compare`: bit-for-bit and round-off comparison, content digests;
* :mod:`.migrate`: ``loosejam archive migrate``, a verified move to a new key;
* :mod:`.ledger`: the committed record of every migration;
* :mod:`.verify`: ``loosejam archive verify`` (drift guard, ledger check) and ``prune``;
* :mod:`.cli`: the command line.
"""

from .compare import ROUNDOFF_RTOL, content_digest, differences
from .migrate import migrate
from .source import engine_digest, library_versions, source_digests
from .store import (
    KEY_CHARS,
    STUDIES,
    ArchiveError,
    Packing,
    archive_status,
    current_packings,
    job_spec,
    key_inputs,
    packing_key,
    study_paths,
)
from .verify import prune, verify

__all__ = [
    "KEY_CHARS", "ROUNDOFF_RTOL", "STUDIES", "ArchiveError", "Packing", "archive_status",
    "content_digest", "current_packings", "differences", "engine_digest", "job_spec",
    "key_inputs", "library_versions", "migrate", "packing_key", "prune", "source_digests",
    "study_paths", "verify",
]
