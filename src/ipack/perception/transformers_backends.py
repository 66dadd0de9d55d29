"""Open-vocabulary detection and segmentation through Hugging Face ``transformers``
(extra ``ipack[vision]``): GroundingDINO boxes from a text prompt, then SAM / SAM 2 masks
inside each box. Weights come from a local directory or a hub id; offline, a missing model
gives one error that lists the files needed and where to put them."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from ipack.errors import IpackError, MissingDependencyError
from ipack.perception.camera import Camera
from ipack.perception.depth_backend import Detection, Plane

DEFAULT_DETECTOR = "IDEA-Research/grounding-dino-tiny"
DEFAULT_SEGMENTERS = {"sam": "facebook/sam-vit-base", "sam2": "facebook/sam2.1-hiera-tiny"}
DEFAULT_PROMPT = "grocery item . food package . bottle . can . carton . fruit . vegetable ."
FILES = (
    "config.json, model.safetensors (or pytorch_model.bin), preprocessor_config.json and, "
    "for GroundingDINO, the tokenizer files (tokenizer.json or vocab.txt, "
    "tokenizer_config.json, special_tokens_map.json)"
)


def _transformers() -> Any:
    try:
        import torch  # noqa: F401
        import transformers
    except ImportError as e:
        raise MissingDependencyError(
            e.name or "transformers", "vision", "the grounding-dino / sam detectors"
        ) from None
    return transformers


def _load(kind: str, cls: Any, source: str) -> Any:
    try:
        return cls.from_pretrained(
            source, local_files_only=Path(source).is_dir() or os.environ.get("HF_HUB_OFFLINE") == "1"
        )
    except (OSError, ValueError) as e:
        raise IpackError(
            f"cannot load the {kind} model from '{source}': {str(e).splitlines()[0][:200]}. "
            f"Put {FILES} in a local folder (e.g. `huggingface-cli download {source} "
            f"--local-dir DIR` on a machine with network) and pass that folder "
            "(--detector-model / --segmenter-model, or IPACK_GROUNDING_DINO / IPACK_SAM); or "
            "use the weight-free '--detector depth'"
        ) from None


class GroundedSegmenter:
    """``grounding-dino``: text-prompted boxes (GroundingDINO) + a mask per box (SAM/SAM 2)."""

    name = "grounding-dino"

    def __init__(
        self,
        detector_model: str | None = None,
        segmenter: str = "sam",
        segmenter_model: str | None = None,
        prompt: str = DEFAULT_PROMPT,
        box_threshold: float = 0.3,
        text_threshold: float = 0.25,
        max_detections: int = 30,
        min_pixels: int = 50,
    ):
        tf = _transformers()
        if segmenter not in DEFAULT_SEGMENTERS:
            raise IpackError(f"unknown segmenter '{segmenter}'; choose sam or sam2")
        det_src = detector_model or os.environ.get("IPACK_GROUNDING_DINO", DEFAULT_DETECTOR)
        seg_src = segmenter_model or os.environ.get("IPACK_SAM", DEFAULT_SEGMENTERS[segmenter])
        self.det_proc = _load("GroundingDINO", tf.AutoProcessor, det_src)
        self.det = _load("GroundingDINO", tf.GroundingDinoForObjectDetection, det_src).eval()
        if segmenter == "sam2":
            try:
                import torchvision  # noqa: F401
            except ImportError:
                raise IpackError(
                    "the sam2 segmenter needs torchvision (transformers' SAM 2 "
                    "image processor uses it); install a torchvision that "
                    "matches your torch, or use --segmenter sam"
                ) from None
            self.seg_proc = _load("SAM 2", tf.Sam2Processor, seg_src)
            self.seg = _load("SAM 2", tf.Sam2Model, seg_src).eval()
        else:
            self.seg_proc = _load("SAM", tf.SamProcessor, seg_src)
            self.seg = _load("SAM", tf.SamModel, seg_src).eval()
        self.segmenter = segmenter
        self.prompt, self.box_threshold, self.text_threshold = prompt, box_threshold, text_threshold
        self.max_detections, self.min_pixels = max_detections, min_pixels

    def boxes(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str]]:
        """(N, 4) pixel boxes x0, y0, x1, y1, scores and labels for the text prompt."""
        import torch
        from PIL import Image

        img = Image.fromarray(rgb)
        inp = self.det_proc(images=img, text=self.prompt, return_tensors="pt")
        with torch.no_grad():
            out = self.det(**inp)
        res = self.det_proc.post_process_grounded_object_detection(
            out,
            inp.input_ids,
            threshold=self.box_threshold,
            text_threshold=self.text_threshold,
            target_sizes=[rgb.shape[:2]],
        )[0]
        boxes = res["boxes"].cpu().numpy().reshape(-1, 4)
        scores = res["scores"].cpu().numpy().reshape(-1)
        # text_labels in current transformers (reading "labels" there warns: ids soon)
        raw = res["text_labels"] if "text_labels" in res else res.get("labels", [])
        labels = [str(x) for x in raw]
        keep = np.argsort(-scores)[: self.max_detections]
        return boxes[keep], scores[keep], [labels[i] if i < len(labels) else "" for i in keep]

    def masks(self, rgb: np.ndarray, boxes: np.ndarray) -> np.ndarray:
        """(N, H, W) boolean masks, one per box."""
        import torch
        from PIL import Image

        if len(boxes) == 0:
            return np.zeros((0, *rgb.shape[:2]), dtype=bool)
        img = Image.fromarray(rgb)
        inp = self.seg_proc(images=img, input_boxes=[boxes.tolist()], return_tensors="pt")
        with torch.no_grad():
            out = self.seg(**inp, multimask_output=False)
        if self.segmenter == "sam2":
            m = self.seg_proc.post_process_masks(out.pred_masks, inp["original_sizes"])[0]
        else:
            m = self.seg_proc.image_processor.post_process_masks(
                out.pred_masks, inp["original_sizes"], inp["reshaped_input_sizes"]
            )[0]
        return m[:, 0].cpu().numpy().astype(bool)

    def detect(
        self, rgb: np.ndarray, depth_m: np.ndarray, camera: Camera, plane: Plane | None
    ) -> list[Detection]:
        H, W = rgb.shape[:2]
        boxes, scores, labels = self.boxes(rgb)
        boxes = np.clip(boxes, 0, [W, H, W, H])
        out = []
        for b, s, lab, m in zip(boxes, scores, labels, self.masks(rgb, boxes)):
            if m.sum() < self.min_pixels:
                continue
            x0, y0, x1, y1 = (int(round(v)) for v in b)
            out.append(
                Detection(mask=m, box=(x0, y0, max(x1, x0 + 1), max(y1, y0 + 1)), score=float(s), label=lab)
            )
        return out
