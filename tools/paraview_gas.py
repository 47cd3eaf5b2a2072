"""Draws one gas field of a run with ParaView, headless, from the run's XDMF
file (a check that what the hdf5 writer wrote opens in ParaView and shows
the gas beside the particles; Debian: paraview, xvfb).

    xvfb-run -a pvpython tools/paraview_gas.py RUN/particles.xmf OUT.png [SNAPSHOT] [FIELD]

SNAPSHOT: the index of the time step (default: the last); FIELD: a cell
field of the gas grid (default: pressure). Prints the time steps, the
particle and grid arrays found, and the picture's path.
"""
import os
import sys

from paraview.simple import ColorBy, CreateView, Render, SaveScreenshot, Show, XDMFReader

xmf, png = sys.argv[1], sys.argv[2]
field = sys.argv[4] if len(sys.argv) > 4 else "pressure"
reader = XDMFReader(FileNames=[xmf])
reader.UpdatePipelineInformation()
times = reader.TimestepValues
t = times[int(sys.argv[3])] if len(sys.argv) > 3 else times[-1]
reader.UpdatePipeline(t)
print(f"{len(times)} time steps, {times[0]} to {times[-1]} s; drawing t = {t} s")
print("particle arrays:", sorted(reader.PointData.keys()))
print("gas arrays:", sorted(reader.CellData.keys()))
if field not in reader.CellData.keys():
    raise SystemExit(f"{xmf}: no gas field '{field}' (the run has no gas grid, or another field name)")
view = CreateView("RenderView")
view.ViewSize = [700, 500]
view.ViewTime = t
shown = Show(reader, view)
ColorBy(shown, ("CELLS", field))
shown.RescaleTransferFunctionToDataRange(True, False)
shown.SetScalarBarVisibility(view, True)
bounds = reader.GetDataInformation().GetBounds()
cx, cz = 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[4] + bounds[5])
view.CameraPosition = [cx, bounds[2] - 10 * (bounds[5] - bounds[4]), cz]
view.CameraFocalPoint = [cx, 0.5 * (bounds[2] + bounds[3]), cz]
view.CameraViewUp = [0, 0, 1]
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.55 * (bounds[5] - bounds[4])
Render(view)
SaveScreenshot(png, view)
print(png, flush=True)
# (pvpython 5.11 under xvfb-run can abort while it tears the render window down, after the picture is saved)
os._exit(0)
