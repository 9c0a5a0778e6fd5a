"""Show a `grainkit dem compress` run's force chains in ParaView:
    pvpython scripts/paraview-force-chains.py RUN/grains.pvd [out.png]
(or in ParaView's Python shell). The grains are drawn translucent, the walls as outlines and
the force-carrying contacts as tubes between grain centres, their radius and colour the
normal force; the last time step is shown, and the animation scrubs through the others."""
import sys

from paraview.simple import (ExtractBlock, GetActiveViewOrCreate, GetAnimationScene,
                             PVDReader, Render, SaveScreenshot, Show, Threshold, Tube,
                             ColorBy, GetColorTransferFunction)

run = PVDReader(FileName=sys.argv[1])
view = GetActiveViewOrCreate("RenderView")
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = run.TimestepValues[-1] if run.TimestepValues else 0.0
# The collection's parts: 0 grains, 1 walls, 2 contacts (grainkit::dem::paraview).
grains = Show(ExtractBlock(Input=run, Selectors=["/Root/grains"]), view)
grains.Opacity = 0.35
ColorBy(grains, ("CELLS", "coordination"))
walls = Show(ExtractBlock(Input=run, Selectors=["/Root/walls"]), view)
walls.SetRepresentationType("Outline")
contacts = ExtractBlock(Input=run, Selectors=["/Root/contacts"])
loaded = Threshold(Input=contacts, Scalars=["CELLS", "loaded"], LowerThreshold=1, UpperThreshold=1)
tubes = Tube(Input=loaded)
tubes.Scalars = ["CELLS", "normal_force"]
tubes.VaryRadius = "By Scalar"
tubes.Radius = 2e-4
tubes.RadiusFactor = 10.0
chains = Show(tubes, view)
ColorBy(chains, ("CELLS", "normal_force"))
GetColorTransferFunction("normal_force").ApplyPreset("Inferno (matplotlib)", True)
view.ResetCamera()
Render(view)
if len(sys.argv) > 2:
    SaveScreenshot(sys.argv[2], view, ImageResolution=[1200, 900])
