"""The survey server (FastAPI): participants rank cards bottom-first; admins see the counts, the
estimated P(a below b) as a heatmap, and export the table as CSV."""

import hashlib
import hmac
import random
import secrets
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ipack.errors import MissingDependencyError, SceneError
from ipack.service.guard import install_guards, tokens_equal
from ipack.survey.page import admin_page, login_page, participant_page
from ipack.survey.store import Rejected, SurveyItem, SurveyStore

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
        from fastapi import Cookie, FastAPI, Header, HTTPException, Query, Request
        from fastapi.responses import (
            FileResponse,
            HTMLResponse,
            JSONResponse,
            PlainTextResponse,
            RedirectResponse,
        )
    except ImportError:
        raise MissingDependencyError("fastapi", "survey", "ipack survey serve") from None
    if subset < 2:
        raise SceneError("subset size must be at least 2")
    store = SurveyStore(db)
    store.set_items(items)
    images = {it.id: it.image for it in items if it.image}
    token = admin_token or secrets.token_urlsafe(24)
    secret = token.encode("utf-8")
    cookie_value = hmac.new(secret, b"ipack-survey-admin-cookie", hashlib.sha256).hexdigest()
    rng = random.Random(seed)
    app = FastAPI(title="ipack survey")
    install_guards(app, max_body_bytes)
    app.state.admin_token = token
    app.state.store = store

    def admin(x_admin_token: str | None, cookie: str | None, token_q: str | None) -> None:
        if token_q is not None:
            raise HTTPException(
                400,
                "the admin token does not go in the URL (URLs land in access logs): send the header "
                "X-Admin-Token, or log in once at /admin/ (a cookie then carries it)",
            )
        if x_admin_token is not None and tokens_equal(x_admin_token, secret):
            return
        if cookie is not None and tokens_equal(cookie, cookie_value.encode()):
            return
        raise HTTPException(401, "admin token missing or wrong (header X-Admin-Token, or log in at /admin/)")

    @app.exception_handler(Rejected)
    async def _rejected(request: Any, exc: Rejected) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=exc.status)

    @app.get("/favicon.ico", include_in_schema=False)
    def favicon() -> Any:
        from fastapi import Response

        return Response(status_code=204)

    @app.get("/", response_class=HTMLResponse)
    def page() -> str:
        return participant_page(consent)

    @app.post("/api/session", response_model=SessionResponse)
    def session(req: SessionRequest) -> SessionResponse:
        sid = secrets.token_hex(16)
        chosen = store.new_session(sid, req.participant, subset, rng)
        return SessionResponse(
            session_id=sid,
            items=[
                SessionItem(id=it.id, name=it.name, image=f"images/{it.id}" if it.image else None)
                for it in chosen
            ],
        )

    @app.post("/api/submit", response_model=Receipt)
    def submit(sub: Submission) -> Receipt:
        return Receipt(**store.submit(sub.session_id, sub.participant, sub.order, min_seconds, max_seconds))

    @app.get("/images/{item_id}")
    def image(item_id: str) -> Any:
        if item_id not in images:
            raise HTTPException(404, f"no image for item '{item_id}'")
        return FileResponse(images[item_id])

    @app.get("/admin/", response_class=HTMLResponse)
    def admin_view(
        x_admin_token: str | None = Header(None),
        ipack_admin: str | None = Cookie(None),
        token_q: str | None = Query(None, alias="token", include_in_schema=False),
    ) -> Any:
        try:
            admin(x_admin_token, ipack_admin, token_q)
        except HTTPException as e:
            if e.status_code != 401:
                raise
            # a first visit gets the login form as a page (200); a wrong header or cookie is a 401
            presented = x_admin_token is not None or ipack_admin is not None
            return HTMLResponse(login_page(wrong=False), status_code=401 if presented else 200)
        return admin_page(store.stats(), store.counts(), [it.id for it in store.items()])

    @app.post("/admin/login", response_class=HTMLResponse)
    async def login(request: Request) -> Any:
        """The login form posts the token in the body; the answer sets an HttpOnly cookie."""
        form = parse_qs((await request.body()).decode("utf-8", "replace"))
        given = (form.get("token") or [""])[0]
        if not hmac.compare_digest(given.encode("utf-8"), secret):
            return HTMLResponse(login_page(wrong=True), status_code=401)
        out = RedirectResponse("/admin/", status_code=303)
        out.set_cookie(
            "ipack_admin", cookie_value, max_age=12 * 3600, path="/admin", httponly=True, samesite="strict"
        )
        return out

    @app.post("/admin/logout")
    def logout() -> Any:
        out = RedirectResponse("/admin/", status_code=303)
        out.delete_cookie("ipack_admin", path="/admin")
        return out

    @app.get("/admin/stats")
    def admin_stats(
        x_admin_token: str | None = Header(None),
        ipack_admin: str | None = Cookie(None),
        token_q: str | None = Query(None, alias="token", include_in_schema=False),
    ) -> dict:
        admin(x_admin_token, ipack_admin, token_q)
        return store.stats()

    @app.get("/admin/export.csv", response_class=PlainTextResponse)
    def export(
        x_admin_token: str | None = Header(None),
        ipack_admin: str | None = Cookie(None),
        token_q: str | None = Query(None, alias="token", include_in_schema=False),
    ) -> Any:
        admin(x_admin_token, ipack_admin, token_q)
        return PlainTextResponse(store.counts().to_csv(), media_type="text/csv")

    return app
