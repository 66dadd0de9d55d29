"""Refit the shipped learned stacking model (``src/ipack/data/stacking_model.json``).

    python scripts/fit_stacking_model.py            # rewrite the shipped file
    python scripts/fit_stacking_model.py --check    # fit into a temporary file and compare

The fit is ``ipack.semantics.fit_preferences`` (logistic regression on the BoxED dev table,
scikit-learn: ``pip install -e ".[fit]"``; sigma and tail from the inner cross-validation with
fixed seeds), so it is deterministic: ``--check`` exits 1 unless a fresh fit gives the shipped
file byte for byte. Extra arguments (``--c C``) go to the fit.
"""

from __future__ import annotations

import sys
import tempfile
from importlib import resources
from pathlib import Path

from ipack.semantics.fit_preferences import main as fit_main
from ipack.semantics.learned import MODEL_FILE


def shipped() -> Path:
    return Path(str(resources.files("ipack.data").joinpath(MODEL_FILE)))


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if "--check" not in args:
        fit_main(args)
        return 0
    args.remove("--check")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / MODEL_FILE
        fit_main([*args, "--out", str(out)])
        same = out.read_bytes() == shipped().read_bytes()
    print(f"{shipped()}: {'identical to a fresh fit' if same else 'DIFFERS from a fresh fit'}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
