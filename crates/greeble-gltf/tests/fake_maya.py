"""A stand-in for Maya's Python API, enough to run a Greeble script's
generate() outside Maya: it records the objects, shaders and shader
assignments the script makes and prints them as JSON.

Usage: python3 fake_maya.py SCRIPT.py
"""
import json
import sys
import types

record = {"objects": [], "instances": [], "shaders": {}, "assigned": {}}

cmds = types.ModuleType("maya.cmds")


def group(empty=True, name=""):
    return name


def parent(node, group):
    return [node]


def _primitive(name, **_):
    record["objects"].append(name)
    return [name, name + "Shape"]


cmds.polyCube = cmds.polyCylinder = cmds.polySphere = _primitive
cmds.group = group
cmds.parent = parent
cmds.xform = lambda node, matrix, worldSpace: None
cmds.rename = lambda old, new: new


def shading_node(kind, asShader, name):
    assert kind == "standardSurface" and asShader
    record["shaders"][name] = {}
    return name


def set_attr(attribute, *values, **kwargs):
    node, attr = attribute.split(".", 1)
    if node in record["shaders"]:
        record["shaders"][node][attr] = list(values) if len(values) > 1 else values[0]


def sets(*nodes, **kwargs):
    if kwargs.get("edit"):
        element = kwargs["forceElement"]
        if element != "initialShadingGroup":
            record["assigned"].setdefault(element, []).append(nodes[0])
        return None
    return kwargs["name"]


def connect_attr(source, target):
    shader = source.split(".")[0]
    assert source.endswith(".outColor") and target.endswith(".surfaceShader") and shader in record["shaders"]


def instance(node, name):
    record["instances"].append(name)
    return [name]


cmds.shadingNode = shading_node
cmds.setAttr = set_attr
cmds.sets = sets
cmds.connectAttr = connect_attr
cmds.instance = instance

om = types.ModuleType("maya.api.OpenMaya")
om.MPoint = lambda x, y, z: (x, y, z)
om.MPointArray = list


class MFnMesh:
    def create(self, points, counts, corners):
        assert sum(counts) == len(corners) and max(corners) < len(points)
        return "mesh"


class MFnDagNode:
    def __init__(self, node):
        self.node = node

    def fullPathName(self):
        return "|" + self.node


om.MFnMesh = MFnMesh
om.MFnDagNode = MFnDagNode

maya = types.ModuleType("maya")
api = types.ModuleType("maya.api")
maya.cmds = cmds
maya.api = api
api.OpenMaya = om
sys.modules.update({"maya": maya, "maya.cmds": cmds, "maya.api": api, "maya.api.OpenMaya": om})

namespace = {}
with open(sys.argv[1]) as script:
    exec(compile(script.read(), sys.argv[1], "exec"), namespace)
namespace["generate"]()
print(json.dumps(record))
