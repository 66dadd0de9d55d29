"""The participant page and the admin page (plain HTML + inline JS/CSS; no network)."""

from __future__ import annotations

import html

from ipack.survey.tables import PairCounts

PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>How would you pack these?</title>
<style>
 body { font-family: system-ui, sans-serif; margin: 2rem auto; max-width: 960px; color: #222; }
 #cards { display: flex; flex-wrap: wrap; gap: 12px; margin: 1rem 0; }
 .card { position: relative; width: 150px; min-height: 110px; border: 2px solid #999;
         border-radius: 10px; padding: 10px; cursor: pointer; background: #fff;
         display: flex; flex-direction: column; align-items: center; justify-content: center;
         text-align: center; user-select: none; }
 .card img { max-width: 120px; max-height: 80px; }
 .card.chosen { border-color: #2a7; background: #eefaf3; }
 .card .rank { position: absolute; top: 4px; left: 8px; font-weight: bold; color: #2a7; }
 button { font-size: 1rem; padding: 0.5rem 1rem; margin-right: 0.5rem; }
 #consent { border: 1px solid #ccc; padding: 1rem; border-radius: 8px; }
</style></head>
<body>
<h1>How would you pack these into a box?</h1>
<div id="consent" hidden><p id="consent-text"></p><button id="agree">I agree</button></div>
<div id="task" hidden>
<p>Click the items in the order you would put them into the box: <b>first = bottom</b>.
Undo if you change your mind, then submit.</p>
<div id="cards"></div>
<button id="undo">Undo</button><button id="submit" disabled>Submit</button>
</div>
<p id="status" role="status"></p>
<button id="again" hidden>Pack another set</button>
<script>
const CONSENT = __CONSENT__;
let participant = localStorage.getItem("ipack-participant");
if (!participant || !/^[0-9a-f]{32}$/.test(participant)) {
  participant = Array.from(crypto.getRandomValues(new Uint8Array(16)),
                           b => b.toString(16).padStart(2, "0")).join("");
  localStorage.setItem("ipack-participant", participant);
}
let session = null, order = [];
const $ = id => document.getElementById(id);
function render() {
  for (const el of document.querySelectorAll(".card")) {
    const k = order.indexOf(el.dataset.id);
    el.classList.toggle("chosen", k >= 0);
    el.querySelector(".rank").textContent = k >= 0 ? String(k + 1) : "";
  }
  $("submit").disabled = !session || order.length !== session.items.length;
  $("undo").disabled = order.length === 0;
}
async function start() {
  $("status").textContent = ""; $("again").hidden = true; order = [];
  const r = await fetch("api/session", {method: "POST", headers: {"content-type": "application/json"},
                                        body: JSON.stringify({participant})});
  if (!r.ok) { $("status").textContent = "Could not start: " + (await r.text()); return; }
  session = await r.json();
  const box = $("cards"); box.innerHTML = "";
  for (const it of session.items) {
    const el = document.createElement("div");
    el.className = "card"; el.dataset.id = it.id; el.setAttribute("role", "button");
    const rank = document.createElement("span"); rank.className = "rank"; el.appendChild(rank);
    if (it.image) {
      const img = document.createElement("img"); img.src = it.image; img.alt = ""; el.appendChild(img);
    }
    const name = document.createElement("div"); name.className = "name"; name.textContent = it.name;
    el.appendChild(name);
    el.addEventListener("click", () => { if (!order.includes(it.id)) { order.push(it.id); render(); } });
    box.appendChild(el);
  }
  $("task").hidden = false; render();
}
$("undo").addEventListener("click", () => { order.pop(); render(); });
$("submit").addEventListener("click", async () => {
  $("submit").disabled = true;
  const r = await fetch("api/submit", {method: "POST", headers: {"content-type": "application/json"},
    body: JSON.stringify({session_id: session.session_id, participant, order})});
  const body = await r.json();
  if (r.ok) { $("status").textContent = "Thank you! Your order was saved."; $("task").hidden = true;
              $("again").hidden = false; }
  else { $("status").textContent = "Not saved: " + body.detail; render(); }
});
$("again").addEventListener("click", start);
$("agree").addEventListener("click", () => { $("consent").hidden = true; start(); });
if (CONSENT) { $("consent-text").textContent = CONSENT; $("consent").hidden = false; } else { start(); }
</script></body></html>
"""


def participant_page(consent: str | None) -> str:
    import json

    return PAGE.replace("__CONSENT__", json.dumps(consent or ""))


def _colour(p: float) -> str:
    """Blue (a rarely below b) -> white (0.5) -> red (a usually below b)."""
    if p >= 0.5:
        t = (p - 0.5) * 2
        return f"rgb(255,{int(255 * (1 - t))},{int(255 * (1 - t))})"
    t = (0.5 - p) * 2
    return f"rgb({int(255 * (1 - t))},{int(255 * (1 - t))},255)"


def heatmap_svg(counts: PairCounts, classes: list[str], cell: int = 28) -> str:
    """P(row below column) as an SVG heatmap with n in each cell's tooltip."""
    pad = 170
    n = len(classes)
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{pad + n * cell + 10}" '
        f'height="{pad + n * cell + 10}" font-size="11" font-family="sans-serif">'
    ]
    for i, a in enumerate(classes):
        y = pad + i * cell
        parts.append(f'<text x="{pad - 4}" y="{y + cell * 0.65}" text-anchor="end">{html.escape(a)}</text>')
        parts.append(
            f'<text transform="translate({pad + i * cell + cell * 0.65},{pad - 4}) '
            f'rotate(-60)">{html.escape(a)}</text>'
        )
        for j, b in enumerate(classes):
            p = counts.p(a, b)
            fill = "#eee" if p is None else _colour(p)
            tip = (
                f"P({a} below {b}) = {p:.2f}, n = {counts.n[(a, b)]}"
                if p is not None
                else f"{a} / {b}: no data"
            )
            parts.append(
                f'<rect class="cell" x="{pad + j * cell}" y="{y}" width="{cell - 1}" '
                f'height="{cell - 1}" fill="{fill}"><title>{html.escape(tip)}</title>'
                "</rect>"
            )
    parts.append("</svg>")
    return "".join(parts)


def login_page(wrong: bool) -> str:
    """The admin login form: the token travels in a POST body, never in a URL."""
    note = '<p id="wrong">Wrong token.</p>' if wrong else ""
    return f"""<!doctype html><html lang="en"><head><meta charset="utf-8">
<title>ipack survey: admin login</title></head><body style="font-family: system-ui; margin: 2rem">
<h1>Survey admin</h1>{note}
<form method="post" action="/admin/login"><label>Admin token
<input id="token" name="token" type="password" autocomplete="current-password" required></label>
<button id="login" type="submit">Log in</button></form></body></html>"""


def admin_page(stats: dict, counts: PairCounts, classes: list[str]) -> str:
    rows = "".join(
        f"<tr><td>{html.escape(k.split('|')[0])}</td><td>{html.escape(k.split('|')[1])}</td>"
        f"<td>{v}</td><td>{counts.n[tuple(k.split('|'))]}</td></tr>"
        for k, v in stats["pairs_shown"].items()
    )
    return f"""<!doctype html><html lang="en"><head><meta charset="utf-8">
<title>ipack survey: admin</title>
<style>body {{ font-family: system-ui, sans-serif; margin: 2rem; }}
td, th {{ padding: 2px 8px; border-bottom: 1px solid #ddd; }}</style></head><body>
<h1>Survey responses</h1>
<p id="counts">{stats["responses"]} responses from {stats["participants"]} participants;
{stats["sessions"]} sessions started; {stats["items"]} items.</p>
<p><a id="export" href="export.csv">Download the preference table (CSV)</a>
 &mdash; the format of BoxED's preferences_dev.csv, usable by <code>ipack score --prefs</code>.</p>
<h2>P(row placed below column)</h2>
{heatmap_svg(counts, classes)}
<h2>Pairs shown and answered</h2>
<table><tr><th>a</th><th>b</th><th>shown</th><th>answered</th></tr>{rows}</table>
</body></html>"""
