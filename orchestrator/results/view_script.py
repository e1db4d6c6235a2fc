
# ---- The view (the same for every run; `mushy view` writes RUN above it) ----------------------
# Parts, each its own switchable pipeline (eye icon in the Pipeline Browser):
#   grains      every grain as its true shape (ellipse in 2D: a flat spheroid seen from +z;
#               spheroid or sphere in 3D), coloured by |sin phi| [2.8]
# (Titles use matplotlib's mathtext: VTK's text drops a plain "|".)
#   interface   the capsule's cavity wall (3D: its section through the axis, plane y = 0)
#   FEM mesh    the capsule mirrored to full width, coloured by effective strain
#   liquid      the active liquid cells (status 0, 1), coloured by pressure (3D: section y = 0)
# In 3D the grains are cut away in front of the plane y = 0 ("grains, y >= 0"); "grains, all"
# is there, hidden. Lengths are shown in mm. Headless:
#   xvfb-run -a pvbatch view.py --png view.png [--time 0.25] [--size 1600x1000]
#   xvfb-run -a pvbatch view.py --frames DIR        (one PNG per stored reduction)
import math
import os
import sys

from paraview.simple import *  # noqa: F401,F403

MM = 1000.0  # shown units per metre


def results_dir():
    try:  # beside this script when it was moved with the results
        here = os.path.dirname(os.path.abspath(__file__))
        if os.path.exists(os.path.join(here, RUN["xdmf"]["grains"] or RUN["xdmf"]["fem"])):
            return here
    except NameError:  # paraview --script does not always set __file__
        pass
    return RUN["dir"]


def options(argv):
    opts = {"png": None, "frames": None, "time": None, "size": "1600x1000", "report": None}
    i = 0
    while i < len(argv):
        key = argv[i][2:] if argv[i].startswith("--") else None
        if key in opts and i + 1 < len(argv):
            opts[key] = argv[i + 1]
            i += 2
        else:
            i += 1
    return opts


def in_mm(source, name, translate_z=0.0, rotate_x=0.0):
    t = Transform(registrationName=name, Input=source)
    t.Transform = "Transform"
    t.Transform.Scale = [MM, MM, MM]
    t.Transform.Rotate = [rotate_x, 0.0, 0.0]
    t.Transform.Translate = [0.0, 0.0, translate_z]
    return t


def lut(array, title, lo, hi, preset):
    table = GetColorTransferFunction(array)
    table.ApplyPreset(preset, True)
    if preset == "Oranges":  # light at 0, so an unstrained capsule is not a dark block
        table.InvertTransferFunction()
    table.RescaleTransferFunction(lo, hi)
    table.AutomaticRescaleRangeMode = "Never"
    GetOpacityTransferFunction(array).RescaleTransferFunction(lo, hi)
    return table


def colour_bar(view, table, title, position):
    bar = GetScalarBar(table, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleFontSize = 18
    bar.LabelFontSize = 16
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.WindowLocation = "Any Location"
    bar.Orientation = "Vertical"
    bar.Position = position
    bar.ScalarBarLength = 0.30
    bar.HorizontalTitle = 1
    bar.RangeLabelFormat = "%-#.3g"
    bar.Visibility = 1
    return bar


def reader(part, name):
    path = os.path.join(DIR, RUN["xdmf"][part])
    return Xdmf3ReaderS(registrationName=name, FileName=[path])


def add_grains(view, parts):
    r = reader("grains", "grains file")
    three_d = RUN["dimension"] == 3
    shown = {}
    sources = [("grains, all", r)]
    if three_d:  # the half behind the plane y = 0, so the sections at y = 0 are seen
        y = Calculator(registrationName="grain y", Input=r)
        y.ResultArrayName = "centre_y"
        y.Function = "coordsY"
        behind = Threshold(registrationName="grains behind y = 0", Input=y)
        behind.Scalars = ["POINTS", "centre_y"]
        behind.LowerThreshold = 0.0
        behind.UpperThreshold = 1e30
        sources = [("grains, all", r), ("grains, y >= 0", behind)]
    for name, src in sources:
        g = Glyph(registrationName=name + " (glyphs, m)", Input=src, GlyphType="Sphere")
        g.OrientationArray = ["POINTS", "axis" if three_d else "major_axis"]
        g.ScaleArray = ["POINTS", "glyph_scale"]
        g.VectorScaleMode = "Scale by Components"
        g.ScaleFactor = 1.0
        g.GlyphMode = "All Points"
        g.GlyphType.ThetaResolution = 24
        g.GlyphType.PhiResolution = 16
        t = in_mm(g, name)
        d = Show(t, view)
        if RUN["round_grains"]:
            d.ColorArrayName = ["POINTS", ""]
            d.AmbientColor = d.DiffuseColor = [0.80, 0.78, 0.72]
        else:
            ColorBy(d, ("POINTS", "sin_phi"))
            d.LookupTable = lut("sin_phi", "|sin phi|", 0.0, 1.0, "Viridis (matplotlib)")
        d.Specular = 0.3
        shown[name] = (t, d, g)
    if three_d:
        Hide(shown["grains, all"][0], view)
    front = shown["grains, y >= 0" if three_d else "grains, all"]
    if not RUN["round_grains"]:
        colour_bar(view, front[1].LookupTable, r"$\vert\sin\varphi\vert$", [0.86, 0.52])
    parts["grains"] = shown["grains, all"][2]  # every grain, for the bounds of the report
    return front


def add_interface(view, parts):
    r = reader("interface", "interface file")
    # 2D: lifted above the grains (they are 2b thick about z = 0) so the wall is not hidden.
    t = in_mm(r, "interface", translate_z=0.0 if RUN["dimension"] == 3 else 10.0 * RUN["b_max_mm"])
    d = Show(t, view)
    d.ColorArrayName = ["POINTS", ""]
    d.AmbientColor = d.DiffuseColor = [0.0, 0.0, 0.0]
    d.LineWidth = 3.0
    d.RenderLinesAsTubes = 1
    parts["interface"] = r
    return d


def add_fem(view, parts):
    r = reader("fem", "FEM mesh file")
    m = Reflect(registrationName="FEM mesh, mirrored (m)", Input=r)
    m.Plane = "X"
    m.CopyInput = 1
    # 3D: the stored (r, z) half stands in the plane y = 0 of space: rotate 90 degrees about x.
    t = in_mm(m, "FEM mesh", rotate_x=90.0 if RUN["dimension"] == 3 else 0.0)
    d = Show(t, view)
    ColorBy(d, ("CELLS", "effective_strain"))
    d.LookupTable = lut("effective_strain", "", 0.0, max(RUN["strain_max"], 1e-6), "Oranges")
    d.SetRepresentationType("Surface With Edges")
    d.EdgeColor = [0.25, 0.25, 0.25]
    colour_bar(view, d.LookupTable, r"effective strain $\bar\varepsilon$", [0.07, 0.52])
    parts["fem"] = r
    return d


def add_liquid(view, parts):
    r = reader("liquid", "liquid cells file")
    active = Threshold(registrationName="active liquid cells", Input=r)
    active.Scalars = ["CELLS", "status"]
    active.LowerThreshold = 0
    active.UpperThreshold = 1
    p = Calculator(registrationName="pressure in " + RUN["pressure_unit"], Input=active)
    p.AttributeType = "Cell Data"
    p.ResultArrayName = "p_shown"
    p.Function = "pressure/%r" % RUN["pressure_factor"]
    src = p
    if RUN["dimension"] == 3:  # the tetrahedra's section by the plane y = 0
        s = Slice(registrationName="liquid section y = 0", Input=p)
        s.SliceType = "Plane"
        s.SliceType.Origin = [0.0, 0.0, 0.0]
        s.SliceType.Normal = [0.0, 1.0, 0.0]
        src = s
    # 2D: a little below the grains' mid-plane so they lie over the cells.
    t = in_mm(src, "liquid", translate_z=0.0 if RUN["dimension"] == 3 else -0.5 * RUN["b_max_mm"])
    d = Show(t, view)
    ColorBy(d, ("CELLS", "p_shown"))
    lo, hi = RUN["pressure_range"]
    d.LookupTable = lut("p_shown", "", lo, hi, "Cool to Warm" if lo < 0 < hi else "Viridis (matplotlib)")
    colour_bar(view, d.LookupTable, "pressure $p$ (%s)" % RUN["pressure_unit"], [0.86, 0.12])
    parts["liquid"] = r
    return d


def place_camera(view):
    x0, x1, y0, y1, z0, z1 = RUN["bounds_mm"]
    c = [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2]
    w, h = view.ViewSize
    if RUN["dimension"] == 3:
        view.CameraParallelProjection = 0
        view.OrientationAxesVisibility = 1
        r = 0.5 * math.sqrt((x1 - x0) ** 2 + (y1 - y0) ** 2 + (z1 - z0) ** 2)
        d = 0.8 * r / math.sin(math.radians(15.0))  # the bounding sphere about fills the 30 degrees
        az, el = math.radians(-25.0), math.radians(18.0)  # from the front (-y), a little above
        view.CameraFocalPoint = c
        view.CameraPosition = [c[0] + d * math.sin(az) * math.cos(el) * -1.0,
                               c[1] - d * math.cos(az) * math.cos(el), c[2] + d * math.sin(el)]
        view.CameraViewUp = [0.0, 0.0, 1.0]
        view.CameraViewAngle = 30.0
        view.CameraParallelScale = r
        return
    view.CameraParallelProjection = 1
    view.OrientationAxesVisibility = 0
    view.CameraFocalPoint = c
    view.CameraPosition = [c[0], c[1], c[2] + 10.0 * max(x1 - x0, y1 - y0)]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    # Room on the left and right for the colour bars.
    view.CameraParallelScale = 0.62 * max(y1 - y0, (x1 - x0) * h / (0.70 * w))


def annotate(view, source):
    title = Text(registrationName="title")
    title.Text = RUN["title"]
    td = Show(title, view)
    td.WindowLocation = "Upper Left Corner"
    td.FontSize = 22
    td.Color = [0.1, 0.1, 0.1]
    when = PythonAnnotation(registrationName="reduction", Input=source)
    when.Expression = '"reduction %.1f %%" % (100.0 * t_value)'
    wd = Show(when, view)
    wd.WindowLocation = "Upper Right Corner"
    wd.FontSize = 22
    wd.Color = [0.1, 0.1, 0.1]


def axes_grid(display):
    grid = display.DataAxesGrid
    grid.GridAxesVisibility = 1
    grid.XTitle, grid.YTitle, grid.ZTitle = "x (mm)", ("z (mm)" if RUN["dimension"] == 3 else "y (mm)"), "z (mm)"
    grid.GridColor = [0.3, 0.3, 0.3]
    grid.XTitleFontSize = grid.YTitleFontSize = 16
    grid.XLabelFontSize = grid.YLabelFontSize = 14
    for k in ("X", "Y", "Z"):
        setattr(grid, k + "TitleColor", [0.1, 0.1, 0.1])
        setattr(grid, k + "LabelColor", [0.1, 0.1, 0.1])
    if RUN["dimension"] == 2:
        grid.AxesToLabel = 3  # min X and min Y faces only


def build(view):
    view.Background = [1.0, 1.0, 1.0]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesLabelColor = [0.1, 0.1, 0.1]
    parts = {}
    frame_display = None
    if RUN["xdmf"]["fem"]:
        frame_display = add_fem(view, parts)
    if RUN["xdmf"]["liquid"]:
        add_liquid(view, parts)
    if RUN["xdmf"]["grains"]:
        _, grains_display, _ = add_grains(view, parts)
        frame_display = frame_display or grains_display
    if RUN["xdmf"]["interface"]:
        frame_display = add_interface(view, parts)
    if RUN["dimension"] == 2 and frame_display is not None:
        axes_grid(frame_display)
    first = parts.get("grains") or parts.get("fem")
    annotate(view, first)
    return parts


def bounds(proxy, t):
    proxy.UpdatePipeline(t)
    b = proxy.GetDataInformation().GetBounds()
    return [v * MM for v in b]


def render_headless(view, parts, opts):
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    times = GetTimeKeeper().TimestepValues
    times = list(times) if hasattr(times, "__len__") else [times]
    times = times or [0.0]
    w, h = (int(v) for v in opts["size"].lower().split("x"))
    view.ViewSize = [w, h]
    place_camera(view)
    report = []
    if opts["png"]:
        t = float(opts["time"]) if opts["time"] is not None else times[-1]
        t = min(times, key=lambda s: abs(s - t))
        view.ViewTime = t
        scene.AnimationTime = t
        SaveScreenshot(opts["png"], view, ImageResolution=[w, h])
        report.append({"time": t, "png": opts["png"]})
    if opts["frames"]:
        os.makedirs(opts["frames"], exist_ok=True)
        for k, t in enumerate(times):
            view.ViewTime = t
            scene.AnimationTime = t
            png = os.path.join(opts["frames"], "frame_%04d.png" % k)
            SaveScreenshot(png, view, ImageResolution=[w, h])
            report.append({"time": t, "png": png})
    if opts["report"]:  # plain lines, for the tests: "bounds PART TIME x0 x1 y0 y1 z0 z1" (mm)
        with open(opts["report"], "w") as out:
            out.write("view_size %d %d\n" % (w, h))
            for entry in report:
                out.write("render %r %s\n" % (entry["time"], entry["png"]))
                for part, proxy in sorted(parts.items()):
                    b = bounds(proxy, entry["time"])
                    out.write("bounds %s %r %s\n" % (part, entry["time"], " ".join(repr(v) for v in b)))

DIR = results_dir()
_view = GetActiveViewOrCreate("RenderView")
_parts = build(_view)
_opts = options(sys.argv[1:])
if _opts["png"] or _opts["frames"]:
    render_headless(_view, _parts, _opts)
else:
    GetAnimationScene().UpdateAnimationUsingDataTimeSteps()
    place_camera(_view)
    Render(_view)
