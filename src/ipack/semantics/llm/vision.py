"""VLM item selection for the perception stage: an image with numbered labels in, the
numbers that are items to pack (with names, dims in metres and masses in kg) out."""

from __future__ import annotations

from string import Template

from ipack.semantics.llm.answers import SeenItem, SelectionAnswer, parse_selection
from ipack.semantics.llm.generator import ask, image_digest, prompt
from ipack.semantics.llm.providers import ChatProvider, Message, make_provider
from ipack.semantics.llm.spec import LLMSpec, parse_spec


def select_items(
    png: bytes, numbers: list[int], spec: LLMSpec | str, hint: str = "", provider: ChatProvider | None = None
) -> tuple[list[SeenItem], dict[str, object]]:
    """Ask a VLM which numbered regions of ``png`` are items to pack.

    Answers are validated (numbers must be labels on the image, each once; dims and masses
    plausible), re-asked on error, and cached by image hash. Returns items and call stats."""
    sp = parse_spec(spec) if isinstance(spec, str) else spec
    prov = provider or make_provider(sp)
    tpl = prompt("perceive")
    user = Template(tpl["user"]).safe_substitute(numbers=", ".join(str(n) for n in numbers), hint=hint)
    parsed, stats = ask(
        prov,
        tpl,
        tpl["system"],
        Message("user", user, images=[png]),
        SelectionAnswer,
        lambda text: parse_selection(text, numbers),
        {"task": "perceive", "image": image_digest(png), "numbers": numbers, "hint": hint},
    )
    return parsed.items, stats
