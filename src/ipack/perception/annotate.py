"""Visual prompting: numbered labels at the centres of detected boxes (Pillow)."""

from __future__ import annotations

import io

import numpy as np

PALETTE = [
    (230, 25, 75),
    (60, 180, 75),
    (0, 130, 200),
    (245, 130, 48),
    (145, 30, 180),
    (70, 240, 240),
    (240, 50, 230),
    (210, 245, 60),
    (250, 190, 212),
    (0, 128, 128),
]


def annotate(
    rgb: np.ndarray,
    boxes: list[tuple[int, int, int, int]],
    masks: list[np.ndarray] | None = None,
    numbers: list[int] | None = None,
    names: list[str] | None = None,
) -> bytes:
    """PNG bytes of ``rgb`` with each box outlined, its mask tinted, and its number drawn in a
    white disc at the box centre (the image the VLM sees)."""
    from PIL import Image, ImageDraw, ImageFont

    img = rgb.astype(float).copy()
    nums = numbers or list(range(1, len(boxes) + 1))
    for k, m in enumerate(masks or []):
        x0, y0, x1, y1 = boxes[k] if k < len(boxes) else (0, 0, m.shape[1], m.shape[0])
        sub, mm = img[y0:y1, x0:x1], m[y0:y1, x0:x1]
        sub[mm] = 0.6 * sub[mm] + 0.4 * np.array(PALETTE[k % len(PALETTE)])
    im = Image.fromarray(img.clip(0, 255).astype(np.uint8))
    draw = ImageDraw.Draw(im)
    try:
        font = ImageFont.load_default(size=18)
    except TypeError:
        font = ImageFont.load_default()
    for k, (x0, y0, x1, y1) in enumerate(boxes):
        col = PALETTE[k % len(PALETTE)]
        draw.rectangle([x0, y0, x1 - 1, y1 - 1], outline=col, width=2)
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        draw.ellipse([cx - 13, cy - 13, cx + 13, cy + 13], fill="white", outline=col, width=2)
        draw.text((cx, cy), str(nums[k]), fill="black", font=font, anchor="mm")
        if names is not None and k < len(names) and names[k]:
            draw.text((x0 + 2, max(0, y0 - 18)), names[k], fill=col, font=font)
    buf = io.BytesIO()
    im.save(buf, format="PNG", compress_level=1)  # 4x faster than the default, ~20 % larger
    return buf.getvalue()
