"""``ipack survey ...`` and ``ipack prefs ...``: collect and pool packing preferences."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import typer

from ipack.cli.common import console, err_console
from ipack.errors import IpackError, MissingDependencyError

survey_app = typer.Typer(no_args_is_help=True, help="Human packing-preference survey.")
prefs_app = typer.Typer(no_args_is_help=True, help="Preference tables: classes, import and merge.")


@survey_app.command("serve")
def survey_serve(
    db: Path = typer.Option(Path("survey.sqlite"), "--db", help="SQLite file (created)."),
    items: Path = typer.Option(..., "--items", help="YAML/JSON list of {id, name, image?}."),
    host: str = typer.Option("127.0.0.1", "--host"),
    port: int = typer.Option(8000, "--port"),
    subset: int = typer.Option(6, "--subset", help="Cards per participant."),
    consent: Optional[str] = typer.Option(None, "--consent", help="Consent text shown first."),
    admin_token_env: Optional[str] = typer.Option(
        None,
        "--admin-token-env",
        help="Environment variable with the admin token (default: a random token, printed).",
    ),
    min_seconds: float = typer.Option(2.0, "--min-seconds", help="Earliest submission after the start."),
    max_seconds: float = typer.Option(3600.0, "--max-seconds", help="Session lifetime."),
) -> None:
    """Serve the survey: participants click cards bottom-first; admin view at /admin/."""
    try:
        import uvicorn
    except ImportError:
        raise MissingDependencyError("uvicorn", "survey", "ipack survey serve") from None
    from ipack.survey.app import create_survey_app, load_items

    token = os.environ.get(admin_token_env) if admin_token_env else None
    if admin_token_env and not token:
        raise IpackError(f"--admin-token-env {admin_token_env}: the variable is not set")
    web = create_survey_app(
        db,
        load_items(items),
        subset=subset,
        consent=consent,
        admin_token=token,
        min_seconds=min_seconds,
        max_seconds=max_seconds,
    )
    if token is None:
        err_console.print(
            f"admin: http://{host}:{port}/admin/ (log in with the token {web.state.admin_token})",
            highlight=False,
            soft_wrap=True,
        )
    uvicorn.run(web, host=host, port=port, log_level="info")


@survey_app.command("export")
def survey_export(
    db: Path = typer.Option(Path("survey.sqlite"), "--db"),
    output: Path = typer.Option(..., "-o", "--output", help="Preference CSV to write."),
) -> None:
    """Write the survey's preference table (BoxED preferences_dev.csv format)."""
    from ipack.survey.store import SurveyStore

    if not db.is_file():
        raise IpackError(f"{db}: no survey database")
    store = SurveyStore(db)
    store.counts().write(output)
    st = store.stats()
    console.print(f"wrote {output} from {st['responses']} responses", highlight=False)


@prefs_app.command("classes")
def prefs_classes(
    prefs: Optional[Path] = typer.Option(
        None, "--prefs", help="Preference CSV (default: the bundled BoxED dev table)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Machine-readable JSON on stdout."),
) -> None:
    """List the preference table's classes and the knowledge-base class each one stands for
    (how 'ipack score' maps items to classes)."""
    from ipack.cli.common import emit_json
    from ipack.metrics import load_preferences
    from ipack.metrics.classes import preference_classes

    table = load_preferences(prefs)
    rows = preference_classes(table.classes)
    if as_json:
        emit_json([r.__dict__ for r in rows])
        return
    console.print(f"{len(rows)} classes in {table.source}:", highlight=False)
    for r in rows:
        kb = f"{r.kb_class} ({r.family})" if r.kb_class else "no knowledge-base class"
        console.print(f"  {r.id:24s} {r.name!r:30s} -> {kb}", highlight=False, markup=False)


@prefs_app.command("import-boxed")
def prefs_import_boxed(
    dataset: Path = typer.Argument(..., metavar="DATASET_DIR"),
    output: Path = typer.Option(..., "-o", "--output"),
    split: str = typer.Option("dev", "--split", help="dev (odd participants), heldout, all."),
) -> None:
    """P(a below b) from the BoxED dataset's p<N>_s<M>/PickPlace_dataset.json files."""
    from ipack.survey import import_boxed

    counts, scenes = import_boxed(dataset, split)
    counts.write(output)
    console.print(f"wrote {output}: {len(counts.rows())} rows from {scenes} scenes", highlight=False)


@prefs_app.command("merge")
def prefs_merge(
    tables: list[Path] = typer.Argument(..., metavar="TABLE..."),
    output: Path = typer.Option(..., "-o", "--output"),
) -> None:
    """Pool preference tables by their counts."""
    from ipack.survey import merge_tables

    merged = merge_tables(tables)
    merged.write(output)
    console.print(f"wrote {output}: {len(merged.rows())} rows from {len(tables)} tables", highlight=False)
