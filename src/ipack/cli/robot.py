"""Robot-side commands: perceive, run, sim, export and view."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional

import typer

from ipack.cli.common import ConstraintsOpt, JsonOpt, console, emit_json, err_console, finish, warn
from ipack.errors import InfeasibleError, IpackError
from ipack.model import ConstraintDerivation, Plan, Scene, load_plan, load_scene, save_json

if TYPE_CHECKING:
    from ipack.execute.task import EpisodeResult
    from ipack.perception.pipeline import Perception

app = typer.Typer()


def _scene_for(plan_obj: Plan, scene_path: Path | None) -> Scene:
    """The scene given, or one rebuilt from the plan (ids as names, no masses)."""
    from ipack.model import Container, Item

    if scene_path is not None:
        return load_scene(scene_path)
    if plan_obj.container_dims is None or not plan_obj.placements:
        raise IpackError(f"the plan has no placements to show (status {plan_obj.status.value})")
    items = [Item(id=p.item_id, dims=tuple(sorted(p.dims, reverse=True))) for p in plan_obj.placements]
    return Scene(
        name=plan_obj.scene_name,
        items=items,
        containers=[Container(id=plan_obj.container_id or "box", dims=plan_obj.container_dims)],
    )


def _check_plan_matches(plan_obj: Plan, scene: Scene) -> None:
    ids = {it.id for it in scene.items}
    missing = [p.item_id for p in plan_obj.placements if p.item_id not in ids]
    if missing:
        raise IpackError(f"the plan places items that are not in the scene: {missing[:5]}")


@app.command()
def view(
    plan_path: Path = typer.Argument(..., metavar="PLAN", help="Plan JSON."),
    scene_path: Optional[Path] = typer.Argument(None, metavar="[SCENE]", help="Scene (names, masses)."),
    output: Path = typer.Option(Path("VIEW.html"), "-o", "--output", help="HTML file to write."),
    png: Optional[Path] = typer.Option(None, "--png", help="Also a static PNG."),
    steps: Optional[Path] = typer.Option(None, "--steps", help="Folder for one PNG per step and steps.md."),
) -> None:
    """Write an interactive, self-contained HTML viewer of PLAN (hover, step slider)."""
    from ipack.viz.viewer import write_steps, write_view

    plan_obj = load_plan(plan_path)
    scene = _scene_for(plan_obj, scene_path)
    _check_plan_matches(plan_obj, scene)
    if scene_path is None:
        from ipack.cli.checks import warn_no_scene

        warn_no_scene("the viewer", masses=False)
    console.print(f"wrote {write_view(plan_obj, output, scene)}", highlight=False)
    if png is not None:
        from ipack.viz import draw_plan

        console.print(f"wrote {draw_plan(scene, plan_obj, png)}", highlight=False)
    if steps is not None:
        files = write_steps(plan_obj, scene, steps)
        console.print(f"wrote {len(files) - 1} step images and {files[-1]}", highlight=False)


def _origin(text: str) -> tuple[float, float, float]:
    try:
        o = tuple(float(v) for v in text.split(","))
    except ValueError:
        o = ()
    if len(o) != 3:
        raise IpackError(f"--origin must be three numbers x,y,z in metres, got '{text}'")
    return o[0], o[1], o[2]


@app.command()
def export(
    plan_path: Path = typer.Argument(..., metavar="PLAN"),
    scene_path: Optional[Path] = typer.Argument(None, metavar="[SCENE]"),
    fmt: str = typer.Option(
        "mjcf",
        "--format",
        "-f",
        help="mjcf (MuJoCo / pybullet.loadMJCF), moveit (ROS 2 "
        "CollisionObject JSON, quaternion xyzw) or pybullet (JSON).",
    ),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="File (default stdout)."),
    frame_id: str = typer.Option(
        "ipack_container", "--frame-id", help="moveit: header.frame_id of every object."
    ),
    origin: str = typer.Option(
        "0,0,0", "--origin", help="Container frame origin in the target frame, metres x,y,z."
    ),
    fixed: bool = typer.Option(False, "--fixed", help="mjcf: no free joints (items welded)."),
) -> None:
    """Export PLAN's poses for robotics tools (frames and quaternion order documented)."""
    from ipack.export import to_collision_objects, to_mjcf, to_pybullet_primitives

    o = _origin(origin)
    plan_obj = load_plan(plan_path)
    scene = _scene_for(plan_obj, scene_path)
    _check_plan_matches(plan_obj, scene)
    if scene_path is None:
        from ipack.cli.checks import warn_no_scene

        warn_no_scene(f"the {fmt} export", masses=fmt != "moveit")
    if fmt == "mjcf":
        text = to_mjcf(plan_obj, scene, origin=o, free=not fixed)
    elif fmt == "moveit":
        text = json.dumps(to_collision_objects(plan_obj, scene, frame_id, o), indent=2)
    elif fmt == "pybullet":
        text = json.dumps(to_pybullet_primitives(plan_obj, scene, o), indent=2)
    else:
        raise IpackError(f"unknown format '{fmt}'; choose mjcf, moveit or pybullet")
    if output is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    else:
        output.write_text(text, encoding="utf-8")
        console.print(f"wrote {output}", highlight=False)


def _perceive_files(
    rgb: Path,
    depth: Path,
    intrinsics: Path,
    detector: str,
    vlm: str | None,
    containers: Path | None,
    options: dict[str, Any] | None = None,
    roi: str | None = None,
    names: str | None = None,
) -> Perception:
    from ipack.perception import Camera, perceive, read_depth, read_rgb
    from ipack.perception.support import roi_mask

    cam = Camera.from_json(intrinsics)
    conts = None
    if containers is not None:
        conts = list(load_scene(containers).containers)
    return perceive(
        read_rgb(rgb),
        read_depth(depth, cam),
        cam,
        detector=detector,
        vlm=vlm,
        containers=conts,
        name=rgb.stem,
        detector_options=options,
        roi=roi_mask(roi, cam.width, cam.height) if roi else None,
        names=names,
    )


IntrinsicsOpt = typer.Option(
    ...,
    "--intrinsics",
    "-K",
    help='K.json: {"K": 3x3, "depth_scale": m per unit, "width", "height", "T_world_camera"?: 4x4}.',
)
DetectorOpt = typer.Option("depth", "--detector", help="depth (no weights) or a registered detector.")
VlmOpt = typer.Option(
    None, "--vlm", help="provider/model that picks and names the items (e.g. openai/gpt-5)."
)
ContainersOpt = typer.Option(
    None, "--containers", help="Scene file whose containers to use (default: the demo's two boxes)."
)
RoiOpt = typer.Option(
    None, "--roi", help="Region of interest: pixel polygon 'x,y x,y x,y ...' or a mask image (non-zero = in)."
)
NamesOpt = typer.Option(
    None,
    "--names",
    help="Item names in the order of the annotated image's numbers, e.g. 'cracker box, soup can, -' "
    "('-' = not an item).",
)


def _detector_options(
    detector: str, model: str | None, segmenter: str, seg_model: str | None
) -> dict[str, Any] | None:
    if detector != "grounding-dino":
        return None
    return {"detector_model": model, "segmenter": segmenter, "segmenter_model": seg_model}


@app.command()
def perceive(
    rgb: Path = typer.Argument(..., metavar="RGB", help="Colour PNG/JPEG."),
    depth: Path = typer.Argument(..., metavar="DEPTH", help="16-bit depth PNG."),
    intrinsics: Path = IntrinsicsOpt,
    detector: str = DetectorOpt,
    vlm: Optional[str] = VlmOpt,
    containers: Optional[Path] = ContainersOpt,
    detector_model: Optional[str] = typer.Option(
        None, "--detector-model", help="grounding-dino: model folder or hub id."
    ),
    segmenter: str = typer.Option("sam", "--segmenter", help="grounding-dino: sam or sam2."),
    segmenter_model: Optional[str] = typer.Option(
        None, "--segmenter-model", help="SAM / SAM 2 model folder or hub id."
    ),
    output: Path = typer.Option(Path("SCENE.json"), "-o", "--output"),
    annotated: Optional[Path] = typer.Option(
        None, "--annotated", help="Annotated PNG (default: next to -o)."
    ),
    roi: Optional[str] = RoiOpt,
    names: Optional[str] = NamesOpt,
) -> None:
    """Detect, measure and name the items of an RGB-D frame; write a plannable scene."""
    options = _detector_options(detector, detector_model, segmenter, segmenter_model)
    res = _perceive_files(rgb, depth, intrinsics, detector, vlm, containers, options, roi, names)
    save_json(res.scene, output)
    ann = annotated or output.with_name(output.stem + "_annotated.png")
    ann.write_bytes(res.annotated_png)
    for w in res.warnings:
        err_console.print(f"[yellow]warning[/]: {w}", highlight=False)
    for it in res.scene.items:
        dims = " x ".join(f"{v * 1000:.0f}" for v in it.dims)
        sources = it.observed.sources if it.observed is not None else {}
        console.print(
            f"{it.id}: {it.label!r} {dims} mm, {it.mass:.3f} kg "
            f"({sources.get('dims_used')}, mass {sources.get('mass_used')})",
            highlight=False,
        )
    console.print(f"wrote {output} and {ann}", highlight=False)


@app.command()
def label(
    scene: Path = typer.Argument(..., metavar="SCENE", help="A scene written by ipack perceive."),
    names: Optional[str] = NamesOpt,
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Default: overwrite SCENE."),
) -> None:
    """Show the numbered items of a perceived scene and ask for their names (or take --names);
    flags sizes that contradict a name; writes the named scene."""
    from ipack.perception.naming import label_order, name_scene

    sc = load_scene(scene)
    ann = scene.with_name(scene.stem + "_annotated.png")
    if ann.exists():
        console.print(f"numbered labels: {ann}", highlight=False)
    answers: str | list[str] = names or []
    if names is None:
        for it in sorted(sc.items, key=label_order):
            n = it.observed.label_number if it.observed is not None else None
            dims = " x ".join(f"{v * 1000:.0f}" for v in it.dims)
            box = f" at pixels {it.observed.box}" if it.observed is not None else ""
            now = f" [{it.name}]" if it.name else ""
            ask = f"{n or it.id}: {dims} mm{box}{now}; name ('-' = no item, Enter = keep)"
            answers.append(typer.prompt(ask, default="", show_default=False).strip())  # type: ignore[union-attr]
    named, warnings = name_scene(sc, answers)
    for w in warnings:
        err_console.print(f"[yellow]warning[/]: {w}", highlight=False)
    save_json(named, output or scene)
    console.print(f"wrote {output or scene} ({len(named.items)} items)", highlight=False)


@app.command()
def run(
    rgb: Path = typer.Argument(..., metavar="RGB"),
    depth: Path = typer.Argument(..., metavar="DEPTH"),
    intrinsics: Path = IntrinsicsOpt,
    detector: str = DetectorOpt,
    vlm: Optional[str] = VlmOpt,
    containers: Optional[Path] = ContainersOpt,
    constraints: str = ConstraintsOpt,
    out: Path = typer.Option(Path("."), "--out", help="Folder for SCENE.json, PLAN.json, PNGs."),
    as_json: bool = JsonOpt,
) -> None:
    """Perceive, reason and plan in one go: RGB-D frame in, validated plan out."""
    from ipack.pipeline import plan as make_plan

    out.mkdir(parents=True, exist_ok=True)
    res = _perceive_files(rgb, depth, intrinsics, detector, vlm, containers)
    save_json(res.scene, out / "SCENE.json")
    (out / "SCENE_annotated.png").write_bytes(res.annotated_png)
    result = make_plan(res.scene, constraints)
    warn(result.derivation, as_json)
    finish(res.scene, result, out / "PLAN.json", out / "PLAN.png", as_json)


def _plan_to_execute(scene: Scene, plan_path: Path | None, derivation: ConstraintDerivation) -> Plan:
    """The plan given (validated against the robot's scene), else one planned for it."""
    from ipack.solve import plan as solve_plan
    from ipack.verify import validate

    if plan_path is None:
        the_plan = solve_plan(scene)  # constraints already derived (before sim_scene)
        if not the_plan.status.has_solution:
            raise InfeasibleError(f"no plan to execute: {the_plan.message}", list(the_plan.conflict))
        the_plan.derivation = derivation
        return the_plan
    the_plan = load_plan(plan_path)
    rep = validate(scene, the_plan)
    if not rep.ok:
        raise IpackError(
            "the plan cannot be executed as given (the robot keeps items as "
            "they lie, shortest side up, and turns them only about z): "
            + "; ".join(v.message for v in rep.violations[:3])
        )
    return the_plan


def _print_episode(name: str, res: EpisodeResult, debug_attach: bool) -> None:
    console.print(
        f"[bold]{name}[/]: {res.success_rate:.0%} of "
        f"{len(res.items)} items packed into '{res.container_id}' "
        f"({res.wall_s:.1f} s wall, {res.sim_s:.0f} s simulated); C plan "
        f"{res.C_plan} / settled {res.C_settled}; density plan "
        f"{res.density_plan:.3f} / settled {res.density_settled:.3f}"
        + ("  [DEBUG ATTACH: not a manipulation result]" if debug_attach else ""),
        highlight=False,
    )
    for it in res.items:
        err = "-" if it.position_error_m is None else f"{it.position_error_m * 1000:.0f} mm"
        console.print(
            f"  {'ok  ' if it.success else 'FAIL'} {it.item_id}: error {err}, "
            f"load {it.peak_load_n:.1f} N / limit {it.crush_limit_n:.1f} N"
            + (f"  ({it.cause})" if it.cause else ""),
            highlight=False,
        )


@app.command()
def sim(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    plan_path: Optional[Path] = typer.Option(
        None, "--plan", help="Plan to execute (default: plan the robot-executable scene first)."
    ),
    constraints: str = ConstraintsOpt,
    seed: int = typer.Option(0, "--seed", help="Start poses on the table."),
    gui: bool = typer.Option(False, "--gui", help="PyBullet's window instead of headless."),
    out: Optional[Path] = typer.Option(
        None, "--out", help="Folder for result.json, final.png (and episode.gif with --gif)."
    ),
    gif: bool = typer.Option(False, "--gif", help="Record an animated GIF (slower)."),
    debug_attach: bool = typer.Option(
        False, "--debug-attach", help="DEBUG ONLY: attach objects to the hand by a constraint (not a result)."
    ),
    as_json: bool = JsonOpt,
) -> None:
    """Pick and place the plan with a simulated Franka Panda (PyBullet, OMPL)."""
    from ipack.execute.task import make_episode, sim_scene
    from ipack.pipeline import derive

    generated, derivation = derive(load_scene(scene_path), constraints)
    warn(derivation, as_json)
    scene = sim_scene(generated)  # constraints first: the robot's scene changes the padding
    the_plan = _plan_to_execute(scene, plan_path, derivation)
    gif_every = 24 if gif else 0
    ep = make_episode(scene, the_plan, seed=seed, gui=gui, debug_attach=debug_attach, gif_every=gif_every)
    try:
        res = ep.run()
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
            (out / "result.json").write_text(json.dumps(res.to_json(), indent=2), encoding="utf-8")
            ep.snapshot(str(out / "final.png"))
            if gif:
                from ipack.viz.animation import write_gif

                write_gif(ep.frames, out / "episode.gif")
    finally:
        ep.close()
    if as_json:
        emit_json(res.to_json())
        return
    _print_episode(scene.name or scene_path.name, res, debug_attach)
