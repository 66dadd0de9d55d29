"""The survey server (FastAPI): participants rank cards bottom-first; admins see the counts, the
estimated P(a below b) as a heatmap, and export the table as CSV."""

from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ipack.errors import MissingDependencyError, SceneError
from ipack.service.guard import install_guards
from ipack.survey.store import SurveyItem

_HEX32 = r"^[0-9a-f]{32}$"


class ItemSpec(BaseModel):
    """One survey card; ``id`` is the class name used in the exported table."""

    model_config = ConfigDict(extra="forbid")
    id: str = Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.\-]+$")
    name: str = Field(min_length=1, max_length=200)
    image: str | None = Field(None, description="Image file, relative to the items file.")


def load_items(path: str | Path) -> list[SurveyItem]:
    """Survey items from YAML/JSON: a list of {id, name, image?} or {items: [...]}."""
    p = Path(path)
    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as e:
        raise SceneError(f"{p}: cannot read survey items: {e}") from None
    if isinstance(data, dict):
        data = data.get("items")
    if not isinstance(data, list) or len(data) < 2:
        raise SceneError(f"{p}: expected a list of at least two items ({{id, name, image?}})")
    out, seen = [], set()
    for k, row in enumerate(data):
        try:
            spec = ItemSpec.model_validate(row)
        except ValidationError as e:
            err = e.errors()[0]
            loc = ".".join(str(x) for x in err["loc"])
            raise SceneError(f"{p}: items[{k}].{loc}: {err['msg']}") from None
        if spec.id in seen:
            raise SceneError(f"{p}: items[{k}].id: duplicate id '{spec.id}'")
        seen.add(spec.id)
        image = None
        if spec.image:
            img = (p.parent / spec.image).resolve()
            if not img.is_file():
                raise SceneError(f"{p}: items[{k}].image: no file {img}")
            image = str(img)
        out.append(SurveyItem(spec.id, spec.name, image))
    return out


class SessionRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    participant: str = Field(pattern=_HEX32, description="Anonymous random id (32 hex).")


class SessionItem(BaseModel):
    id: str
    name: str
    image: str | None = None


class SessionResponse(BaseModel):
    session_id: str
    items: list[SessionItem]


class Submission(BaseModel):
    model_config = ConfigDict(extra="forbid")
    session_id: str = Field(pattern=_HEX32)
    participant: str = Field(pattern=_HEX32)
    order: list[str] = Field(
        min_length=1, max_length=200, description="Item ids in packing order, first = bottom."
    )


class Receipt(BaseModel):
    session_id: str
    stored: bool
    duplicate: bool


def create_survey_app(
    db: str | Path,
    items: list[SurveyItem],
    subset: int = 6,
    consent: str | None = None,
    admin_token: str | None = None,
    min_seconds: float = 2.0,
    max_seconds: float = 3600.0,
    seed: int | None = None,
    max_body_bytes: int = 65_536,
) -> Any:
    """The app; ``admin_token`` None generates one (read it from ``app.state.admin_token``)."""
    try:
        from fastapi import FastAPI

        from ipack.survey import routes
    except ImportError:
        raise MissingDependencyError("fastapi", "survey", "ipack survey serve") from None
    if subset < 2:
        raise SceneError("subset size must be at least 2")
    rt = routes.SurveyRuntime(db, items, subset, consent, admin_token, min_seconds, max_seconds, seed)
    app = FastAPI(title="ipack survey")
    install_guards(app, max_body_bytes)
    app.state.admin_token = rt.token
    app.state.store = rt.store
    app.state.survey = rt
    app.add_exception_handler(routes.Rejected, routes.rejected)
    app.include_router(routes.router)
    return app
