"""The shipped Foxglove layout (hexa_panel/foxglove/hexa_layout.json) names only what the hexa_foxglove node
serves: its plotted topics are bridged channels, its URDF the node's asset, its panels the 3D view, the angles, the
pose and the wrench.
"""
from __future__ import annotations

import json
from pathlib import Path

from hexa_msgs_py import names
from hexa_panel.foxglove_node import BRIDGED, URDF_URI

LAYOUT = Path(__file__).resolve().parent.parent / "hexa_panel" / "foxglove" / "hexa_layout.json"


def test_the_layout_plots_bridged_topics_and_loads_the_served_urdf():
    layout = json.loads(LAYOUT.read_text())
    panels = layout["configById"]
    plotted = {p["value"].split(".")[0] for key, cfg in panels.items() if key.startswith("Plot!")
               for p in cfg["paths"]}
    assert plotted == {names.JOINT_STATES, names.JOINT_REFERENCE, names.PLATE_POSE, names.POSE_DESIRED,
                       names.FT_WRENCH}
    assert plotted <= set(BRIDGED)
    urdf_layers = [layer for layer in panels["3D!hexa"]["layers"].values() if layer["layerId"] == "foxglove.Urdf"]
    assert [layer["url"] for layer in urdf_layers] == [URDF_URI]

    def leaves(node) -> set[str]:
        return {node} if isinstance(node, str) else leaves(node["first"]) | leaves(node["second"])

    assert leaves(layout["layout"]) == set(panels)
