"""Run by ParaView's pvbatch (not importable from parsph): draw one time step of an XDMF
sidecar in 3-D and save it as a PNG. Fluid particles as shaded spheres coloured by speed
|velocity| (m/s), wall particles as translucent grey spheres, seen obliquely from above.

    pvbatch --no-mpi paraview_scene.py FILE.xdmf TIME PNG WIDTH HEIGHT RADIUS TITLE

TIME: one of the file's time values (s); RADIUS: sphere radius (m), about dx/2.
The file is read with Xdmf3ReaderT, whose output has one block per grid: "fluid" and
"boundary", suffixed [k] at the k-th time step (the reader makes repeated names unique).
"""

import sys

from paraview import simple
from vtkmodules.vtkCommonDataModel import vtkDataAssembly


def _blocks(reader, time):
    """{grid name without its [k] suffix: ExtractBlock of that block} at `time`."""
    reader.UpdatePipeline(time)
    data = reader.GetClientSideObject().GetOutputDataObject(0)
    out = {}
    for i in range(data.GetNumberOfBlocks()):
        name = data.GetMetaData(i).Get(data.NAME())
        selector = f"/Root/{vtkDataAssembly.MakeValidNodeName(name)}"
        out[name.split("[")[0]] = simple.ExtractBlock(Input=reader, Selectors=[selector])
    return out


def _spheres(display, radius):
    display.SetRepresentationType("Point Gaussian")
    display.ShaderPreset = "Sphere"
    display.GaussianRadius = radius


def main(path, time, png, width, height, radius, title):
    reader = simple.Xdmf3ReaderT(FileName=path)
    blocks = _blocks(reader, time)
    view = simple.CreateView("RenderView")
    view.ViewSize = [width, height]
    view.ViewTime = time
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    view.UseColorPaletteForBackground = 0
    view.EnableRenderOnInteraction = 0
    view.UseFXAA = 1

    water = simple.Show(blocks["fluid"], view)
    _spheres(water, radius)
    speed = simple.GetColorTransferFunction("velocity")
    speed.ApplyPreset("Turbo", True)
    simple.ColorBy(water, ("POINTS", "velocity", "Magnitude"))
    water.RescaleTransferFunctionToDataRange(False, True)
    bar = simple.GetScalarBar(speed, view)
    bar.Title = "speed [m/s]"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.WindowLocation = "Any Location"
    bar.Position = [0.86, 0.25]
    bar.RangeLabelFormat = "%.2f"
    bar.ScalarBarLength = 0.5
    water.SetScalarBarVisibility(view, True)

    if "boundary" in blocks:
        walls = simple.Show(blocks["boundary"], view)
        _spheres(walls, radius)
        walls.ColorArrayName = ["POINTS", ""]
        walls.AmbientColor = walls.DiffuseColor = [0.55, 0.6, 0.68]
        walls.Opacity = 0.12

    label = simple.Text(Text=title)
    text = simple.Show(label, view)
    text.Color = [0.1, 0.1, 0.1]
    text.FontSize = 14
    text.WindowLocation = "Upper Left Corner"

    simple.Render(view)  # the first render resets the camera: set it afterwards
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraPosition = [-0.9, -2.2, 1.6]  # from the front left, above: only a direction
    view.ResetCamera(False)
    view.CameraParallelProjection = 0
    view.GetActiveCamera().Dolly(1.1)
    simple.Render(view)
    simple.SaveScreenshot(png, view, ImageResolution=[width, height], TransparentBackground=0)


if __name__ == "__main__":
    a = sys.argv[1:]
    main(a[0], float(a[1]), a[2], int(a[3]), int(a[4]), float(a[5]), a[6])
