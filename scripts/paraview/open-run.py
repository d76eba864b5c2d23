"""Opens a sph-vis run in ParaView looking like its frames, and writes a screenshot or an animation.

    pvpython scripts/paraview/open-run.py OUTPUT_DIR [--screenshot FILE.png] [--time T]
    pvpython scripts/paraview/open-run.py OUTPUT_DIR --animation FILE.png   # FILE.0000.png, ...

OUTPUT_DIR is a run's folder with particles.pvd (the outputs vtp, with frame-every). The series'
part 0 is the particles, part 1 the walls (box.vtp). The particles are drawn as discs of radius
h/2 coloured by the frames' field, colour map and range (from run.json), with the frames' colours
for values beyond the range; the walls in the frames' grey. In the ParaView GUI, run it from
View > Python Shell (Run Script) with OUTPUT_DIR in sys.argv, or pass no output file to only set
the pipeline up.
"""

import argparse
import json
import os
import sys

from paraview import simple

# ParaView's presets that hold the same colours as the frames' maps.
PRESETS = {"viridis": "Viridis (matplotlib)", "inferno": "Inferno (matplotlib)", "coolwarm": "Cool to Warm",
           "grey": "Grayscale"}
WALL_COLOUR = [0.15, 0.15, 0.15]  # FrameRenderer::wall_colour


def main(argv):
    parser = argparse.ArgumentParser(description="Open a sph-vis run in ParaView as its frames show it.")
    parser.add_argument("output_dir")
    parser.add_argument("--screenshot", help="write one image of the time --time (default: the last)")
    parser.add_argument("--time", type=float, help="simulated time of the screenshot [s]")
    parser.add_argument("--animation", help="write every time as FILE.NNNN.png")
    args = parser.parse_args(argv)

    run_json = os.path.join(args.output_dir, "run.json")
    series_file = os.path.join(args.output_dir, "particles.pvd")
    for needed in (run_json, series_file):
        if not os.path.isfile(needed):
            sys.exit("open-run.py: %s: no such file (a run with vtp in its outputs and frame-every leaves it)" % needed)
    with open(run_json) as f:
        run = json.load(f)
    frames = run["frames"]
    rendering = run.get("rendering", {})
    field = frames["color_by"]
    low, high = rendering.get("colour_range_low", 0.0), rendering.get("colour_range_high", 0.0)

    series = simple.PVDReader(FileName=series_file)
    particles = simple.ExtractBlock(Input=series, Selectors=["/Root/Block0"])
    walls = simple.ExtractBlock(Input=series, Selectors=["/Root/Block1"])

    view = simple.GetActiveViewOrCreate("RenderView")
    view.ViewSize = [frames["width"], frames["height"]]
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0

    shown = simple.Show(particles, view)
    shown.SetRepresentationType("Point Gaussian")
    shown.ShaderPreset = "Plain circle"
    shown.GaussianRadius = 0.5 * frames["h"]
    simple.ColorBy(shown, ("POINTS", field))
    table = simple.GetColorTransferFunction(field)
    table.ApplyPreset(PRESETS[frames["colormap"]], True)
    if high > low:  # the run drew frames: their range
        table.RescaleTransferFunction(low, high)
        table.AutomaticRescaleRangeMode = "Never"
    table.UseAboveRangeColor = 1
    table.AboveRangeColor = frames["above_range_colour"]
    table.UseBelowRangeColor = 1
    table.BelowRangeColor = frames["below_range_colour"]
    bar = simple.GetScalarBar(table, view)
    bar.Title = "%s [%s]" % (field, frames["unit"])
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.AddRangeLabels = 0
    shown.SetScalarBarVisibility(view, True)

    wall_display = simple.Show(walls, view)
    wall_display.SetRepresentationType("Surface")
    wall_display.ColorArrayName = ["POINTS", ""]  # one colour, not a field
    wall_display.AmbientColor = wall_display.DiffuseColor = WALL_COLOUR

    # The whole box, seen from +z with a parallel projection, as the frames frame it.
    box = run["box"]
    centre = [0.5 * (box["x0"] + box["x1"]), 0.5 * (box["y0"] + box["y1"]), 0.0]
    view.CameraPosition = [centre[0], centre[1], 10.0]
    view.CameraFocalPoint = centre
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    aspect = float(frames["width"]) / frames["height"]
    view.CameraParallelScale = 0.55 * max(box["y1"] - box["y0"], (box["x1"] - box["x0"]) / aspect)

    try:
        times = list(series.TimestepValues)  # a property of ParaView's, not a list
    except TypeError:  # a series of one time gives a number
        times = [series.TimestepValues]
    if args.screenshot:
        view.ViewTime = args.time if args.time is not None else times[-1]
        simple.Render(view)
        simple.SaveScreenshot(args.screenshot, view, ImageResolution=view.ViewSize)
    if args.animation:
        scene = simple.GetAnimationScene()
        scene.UpdateAnimationUsingDataTimeSteps()
        simple.SaveAnimation(args.animation, view, ImageResolution=view.ViewSize)
    return 0


if __name__ == "__main__":
    status = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    # ParaView 5.11 on Mesa's GLX fails in its own teardown (X error GLXBadContext, exit code 1)
    # after every file is written and closed: leave without it.
    os._exit(status)
