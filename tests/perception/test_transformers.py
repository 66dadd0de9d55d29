"""The grounding-dino + sam backend end to end with tiny randomly initialised models of the
same classes (no download): the real transformers pre- and post-processing runs."""

from __future__ import annotations

import pytest

from ipack.errors import IpackError
from ipack.perception import perceive
from ipack.perception.synthetic import Solid, look_down_camera, render

torch = pytest.importorskip("torch")
tf = pytest.importorskip("transformers")


@pytest.fixture(scope="module")
def tiny_models(tmp_path_factory):
    root = tmp_path_factory.mktemp("models")
    gd, sam = root / "gdino", root / "sam"
    gd.mkdir()
    vocab = [
        "[PAD]",
        "[UNK]",
        "[CLS]",
        "[SEP]",
        "[MASK]",
        ".",
        "grocery",
        "item",
        "food",
        "package",
        "bottle",
        "can",
        "carton",
        "fruit",
        "vegetable",
    ]
    (gd / "vocab.txt").write_text("\n".join(vocab))
    tok = tf.BertTokenizerFast(vocab_file=str(gd / "vocab.txt"))
    backbone = tf.SwinConfig(
        image_size=64,
        patch_size=4,
        embed_dim=8,
        depths=[1, 1, 1, 1],
        num_heads=[1, 1, 1, 1],
        window_size=4,
        out_features=["stage2", "stage3", "stage4"],
    )
    text = tf.BertConfig(
        vocab_size=len(vocab),
        hidden_size=16,
        num_hidden_layers=1,
        num_attention_heads=2,
        intermediate_size=16,
        max_position_embeddings=64,
    )
    cfg = tf.GroundingDinoConfig(
        backbone_config=backbone,
        text_config=text,
        d_model=32,
        encoder_layers=1,
        decoder_layers=2,
        encoder_ffn_dim=32,
        decoder_ffn_dim=32,
        encoder_attention_heads=2,
        decoder_attention_heads=2,
        num_queries=8,
        encoder_n_points=2,
        decoder_n_points=2,
        max_text_len=32,
        use_timm_backbone=False,
        use_pretrained_backbone=False,
    )
    torch.manual_seed(0)
    tf.GroundingDinoForObjectDetection(cfg).save_pretrained(gd)
    tf.GroundingDinoProcessor(
        image_processor=tf.GroundingDinoImageProcessor(size={"shortest_edge": 64, "longest_edge": 96}),
        tokenizer=tok,
    ).save_pretrained(gd)
    scfg = tf.SamConfig(
        vision_config=tf.SamVisionConfig(
            hidden_size=16,
            num_hidden_layers=1,
            num_attention_heads=2,
            image_size=64,
            patch_size=8,
            output_channels=16,
            mlp_dim=32,
            global_attn_indexes=[0],
            window_size=4,
            num_pos_feats=8,
        ),
        prompt_encoder_config=tf.SamPromptEncoderConfig(
            hidden_size=16, image_size=64, patch_size=8, mask_input_channels=4
        ),
        mask_decoder_config=tf.SamMaskDecoderConfig(
            hidden_size=16, mlp_dim=32, num_hidden_layers=1, num_attention_heads=2, iou_head_hidden_dim=16
        ),
    )
    tf.SamModel(scfg).save_pretrained(sam)
    tf.SamProcessor(
        image_processor=tf.SamImageProcessorPil(
            size={"longest_edge": 64}, pad_size={"height": 64, "width": 64}
        )
    ).save_pretrained(sam)
    return str(gd), str(sam)


def test_grounding_dino_and_sam_end_to_end(tiny_models):
    from ipack.perception.transformers_backends import GroundedSegmenter

    gd, sam = tiny_models
    cam = look_down_camera(width=160, height=120, f=150.0)
    rgb, depth, _ = render(
        cam, [Solid(0.0, 0.0, 0.3, (0.2, 0.12, 0.08)), Solid(0.15, 0.1, 0.0, (0.07, 0.07, 0.1), "cylinder")]
    )
    seg = GroundedSegmenter(
        detector_model=gd, segmenter_model=sam, box_threshold=0.0, text_threshold=0.0, min_pixels=1
    )
    boxes, scores, labels = seg.boxes(rgb)
    assert boxes.shape == (8, 4) and len(labels) == 8  # one per query of the tiny model
    assert (boxes[:, 2] >= boxes[:, 0]).all() and (boxes[:, 3] >= boxes[:, 1]).all()
    dets = seg.detect(rgb, depth, cam, None)
    assert all(d.mask.shape == (120, 160) and d.mask.dtype == bool for d in dets)
    assert all(0 <= d.box[0] < d.box[2] <= 160 and 0 <= d.box[1] < d.box[3] <= 120 for d in dets)
    try:
        res = perceive(
            rgb,
            depth,
            cam,
            detector="grounding-dino",
            detector_options={
                "detector_model": gd,
                "segmenter_model": sam,
                "box_threshold": 0.0,
                "text_threshold": 0.0,
                "min_pixels": 1,
            },
        )
    except IpackError as e:  # random weights may segment nothing measurable; say so clearly
        assert "no items found" in str(e)
    else:
        assert all(it.observed.detector == "grounding-dino" for it in res.scene.items)


def test_missing_weights_are_one_clear_error(tmp_path, monkeypatch):
    from ipack.perception.transformers_backends import GroundedSegmenter

    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    with pytest.raises(
        IpackError, match="cannot load the GroundingDINO model.*config.json.*--detector depth"
    ):
        GroundedSegmenter(detector_model=str(tmp_path / "nothing-here"))
