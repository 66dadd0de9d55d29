import numpy as np
from PIL import Image

from ipack.viz.animation import write_gif


def test_gif_holds_every_frame_in_order(tmp_path):
    frames = [np.full((8, 12, 3), v, dtype=np.uint8) for v in (0, 120, 250)]
    path = tmp_path / "episode.gif"
    write_gif(frames, path)
    with Image.open(path) as im:
        assert im.size == (12, 8) and im.n_frames == 3
        seen = []
        for k in range(im.n_frames):
            im.seek(k)
            seen.append(int(np.asarray(im.convert("RGB"))[0, 0, 0]))
        assert im.info["duration"] == 100
    assert seen == [0, 120, 250]


def test_no_frames_writes_no_file(tmp_path):
    write_gif([], tmp_path / "none.gif")
    assert not (tmp_path / "none.gif").exists()
