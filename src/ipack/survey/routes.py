"""The survey server's routes at module level (needs fastapi: ``ipack[survey]``).

Every route reads the survey's store, items and admin secret from ``request.app.state.survey``
(a ``SurveyRuntime``, set by ``create_survey_app``), so no route is a closure."""

from __future__ import annotations

import hashlib
import hmac
import random
import secrets
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs

from fastapi import APIRouter, Cookie, Depends, Header, HTTPException, Query, Request, Response
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, PlainTextResponse, RedirectResponse

from ipack.service.guard import tokens_equal
from ipack.survey.app import Receipt, SessionItem, SessionRequest, SessionResponse, Submission
from ipack.survey.page import admin_page, login_page, participant_page
from ipack.survey.store import Rejected, SurveyItem, SurveyStore


class SurveyRuntime:
    """One survey server's store, items, session settings and admin secret."""

    def __init__(
        self,
        db: str | Path,
        items: list[SurveyItem],
        subset: int,
        consent: str | None,
        admin_token: str | None,
        min_seconds: float,
        max_seconds: float,
        seed: int | None,
    ):
        self.store = SurveyStore(db)
        self.store.set_items(items)
        self.images = {it.id: it.image for it in items if it.image}
        self.token = admin_token or secrets.token_urlsafe(24)
        self.secret = self.token.encode("utf-8")
        self.cookie_value = hmac.new(self.secret, b"ipack-survey-admin-cookie", hashlib.sha256).hexdigest()
        self.rng = random.Random(seed)
        self.subset, self.consent = subset, consent
        self.min_seconds, self.max_seconds = min_seconds, max_seconds

    def admin(self, x_admin_token: str | None, cookie: str | None, token_q: str | None) -> None:
        """400 for a token in the URL; 401 unless the header or the login cookie is right."""
        if token_q is not None:
            raise HTTPException(
                400,
                "the admin token does not go in the URL (URLs land in access logs): send the header "
                "X-Admin-Token, or log in once at /admin/ (a cookie then carries it)",
            )
        if x_admin_token is not None and tokens_equal(x_admin_token, self.secret):
            return
        if cookie is not None and tokens_equal(cookie, self.cookie_value.encode()):
            return
        raise HTTPException(401, "admin token missing or wrong (header X-Admin-Token, or log in at /admin/)")


async def survey(request: Request) -> SurveyRuntime:
    """The server's ``SurveyRuntime`` (a dependency of every route)."""
    rt: SurveyRuntime = request.app.state.survey
    return rt


async def rejected(request: Any, exc: Exception) -> JSONResponse:
    """A submission the store refuses, with the status it names."""
    assert isinstance(exc, Rejected)
    return JSONResponse({"detail": str(exc)}, status_code=exc.status)


router = APIRouter()


@router.get("/favicon.ico", include_in_schema=False)
def favicon() -> Any:
    return Response(status_code=204)


@router.get("/", response_class=HTMLResponse)
def page(rt: SurveyRuntime = Depends(survey)) -> str:
    return participant_page(rt.consent)


@router.post("/api/session", response_model=SessionResponse)
def session(req: SessionRequest, rt: SurveyRuntime = Depends(survey)) -> SessionResponse:
    sid = secrets.token_hex(16)
    chosen = rt.store.new_session(sid, req.participant, rt.subset, rt.rng)
    return SessionResponse(
        session_id=sid,
        items=[
            SessionItem(id=it.id, name=it.name, image=f"images/{it.id}" if it.image else None)
            for it in chosen
        ],
    )


@router.post("/api/submit", response_model=Receipt)
def submit(sub: Submission, rt: SurveyRuntime = Depends(survey)) -> Receipt:
    return Receipt(
        **rt.store.submit(sub.session_id, sub.participant, sub.order, rt.min_seconds, rt.max_seconds)
    )


@router.get("/images/{item_id}")
def image(item_id: str, rt: SurveyRuntime = Depends(survey)) -> Any:
    if item_id not in rt.images:
        raise HTTPException(404, f"no image for item '{item_id}'")
    return FileResponse(rt.images[item_id])


@router.get("/admin/", response_class=HTMLResponse)
def admin_view(
    x_admin_token: str | None = Header(None),
    ipack_admin: str | None = Cookie(None),
    token_q: str | None = Query(None, alias="token", include_in_schema=False),
    rt: SurveyRuntime = Depends(survey),
) -> Any:
    try:
        rt.admin(x_admin_token, ipack_admin, token_q)
    except HTTPException as e:
        if e.status_code != 401:
            raise
        # a first visit gets the login form as a page (200); a wrong header or cookie is a 401
        presented = x_admin_token is not None or ipack_admin is not None
        return HTMLResponse(login_page(wrong=False), status_code=401 if presented else 200)
    return admin_page(rt.store.stats(), rt.store.counts(), [it.id for it in rt.store.items()])


@router.post("/admin/login", response_class=HTMLResponse)
async def login(request: Request, rt: SurveyRuntime = Depends(survey)) -> Any:
    """The login form posts the token in the body; the answer sets an HttpOnly cookie."""
    form = parse_qs((await request.body()).decode("utf-8", "replace"))
    given = (form.get("token") or [""])[0]
    if not hmac.compare_digest(given.encode("utf-8"), rt.secret):
        return HTMLResponse(login_page(wrong=True), status_code=401)
    out = RedirectResponse("/admin/", status_code=303)
    out.set_cookie(
        "ipack_admin", rt.cookie_value, max_age=12 * 3600, path="/admin", httponly=True, samesite="strict"
    )
    return out


@router.post("/admin/logout")
def logout() -> Any:
    out = RedirectResponse("/admin/", status_code=303)
    out.delete_cookie("ipack_admin", path="/admin")
    return out


@router.get("/admin/stats")
def admin_stats(
    x_admin_token: str | None = Header(None),
    ipack_admin: str | None = Cookie(None),
    token_q: str | None = Query(None, alias="token", include_in_schema=False),
    rt: SurveyRuntime = Depends(survey),
) -> dict:
    rt.admin(x_admin_token, ipack_admin, token_q)
    return rt.store.stats()


@router.get("/admin/export.csv", response_class=PlainTextResponse)
def export(
    x_admin_token: str | None = Header(None),
    ipack_admin: str | None = Cookie(None),
    token_q: str | None = Query(None, alias="token", include_in_schema=False),
    rt: SurveyRuntime = Depends(survey),
) -> Any:
    rt.admin(x_admin_token, ipack_admin, token_q)
    return PlainTextResponse(rt.store.counts().to_csv(), media_type="text/csv")
