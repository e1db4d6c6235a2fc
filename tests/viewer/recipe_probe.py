# The recipes of docs/results_layout.md ("The XDMF sidecars"), run as written, for the viewer
# tests:  pvbatch recipe_probe.py RUN_DIR OUT.txt
# Writes, per stored reduction, the bounds (m) of the Glyph output on results_grains.xdmf and of
# each other part file it finds, and the arrays each part carries:
#   glyph TIME x0 x1 y0 y1 z0 z1
#   part NAME TIME x0 x1 y0 y1 z0 z1
#   arrays NAME a b c ...
import os
import sys

from paraview.simple import *  # noqa: F401,F403

run_dir, out_path = sys.argv[1], sys.argv[2]


def times_of(reader):
    t = reader.TimestepValues
    if t is None:
        return [0.0]
    return list(t) if hasattr(t, "__len__") else [t]


out = open(out_path, "w")

# Recipe: open results_grains.xdmf (Xdmf3 Reader), Glyph: Glyph Type Sphere, Orientation Array
# major_axis (2D) or axis (3D), Scale Array glyph_scale, Vector Scale Mode Scale by Components,
# Scale Factor 1, Glyph Mode All Points.
grains = Xdmf3ReaderS(FileName=[os.path.join(run_dir, "results_grains.xdmf")])
grains.UpdatePipeline(times_of(grains)[0])
names = grains.PointData.keys()
out.write("arrays grains %s\n" % " ".join(names))
glyph = Glyph(Input=grains, GlyphType="Sphere")
glyph.OrientationArray = ["POINTS", "axis" if "axis" in names else "major_axis"]
glyph.ScaleArray = ["POINTS", "glyph_scale"]
glyph.VectorScaleMode = "Scale by Components"
glyph.ScaleFactor = 1.0
glyph.GlyphMode = "All Points"
glyph.GlyphType.ThetaResolution = 24
glyph.GlyphType.PhiResolution = 16
for t in times_of(grains):
    glyph.UpdatePipeline(t)
    b = glyph.GetDataInformation().GetBounds()
    out.write("glyph %r %s\n" % (t, " ".join(repr(v) for v in b)))

for part in ("interface", "liquid", "fem"):
    path = os.path.join(run_dir, "results_%s.xdmf" % part)
    if not os.path.exists(path):
        continue
    r = Xdmf3ReaderS(FileName=[path])
    r.UpdatePipeline(times_of(r)[0])
    out.write("arrays %s %s\n" % (part, " ".join(list(r.PointData.keys()) + list(r.CellData.keys()))))
    for t in times_of(r):
        r.UpdatePipeline(t)
        b = r.GetDataInformation().GetBounds()
        out.write("part %s %r %s\n" % (part, t, " ".join(repr(v) for v in b)))
out.close()
