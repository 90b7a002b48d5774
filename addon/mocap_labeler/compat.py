"""Every difference between the Blender versions the add-on supports (3.4 to 5.x).

The rest of the add-on asks this module, never `bpy.app.version`. Differences
are detected by feature (hasattr) where the API allows it:
- 4.4 layered ("slotted") actions: F-curves live in a channelbag of the
  action's first keyframe strip, one per slot; `Action.fcurves` is only a proxy
  for the first slot in 4.4 and is gone in 5.0.
- 4.0 bone collections replace armature layers (not needed by the scene layer);
  dict context overrides are gone: `context.temp_override` (3.2+) is the way.
"""

from __future__ import annotations

import bpy


def _has_property(rna_type, name: str) -> bool:
    # RNA properties are not Python attributes of the class: ask bl_rna.
    return name in rna_type.bl_rna.properties


# Slotted actions exist when the Action type has slots and layers (4.4+).
HAS_SLOTTED_ACTIONS = _has_property(bpy.types.Action, "slots") and _has_property(bpy.types.Action, "layers")


def _channelbag(action, slot, ensure: bool):
    """The channelbag of `slot` in the action's first keyframe strip, or None."""
    if slot is None:
        return None
    layers = action.layers
    if len(layers) == 0:
        if not ensure:
            return None
        layers.new("Layer")
    layer = layers[0]
    if len(layer.strips) == 0:
        if not ensure:
            return None
        layer.strips.new(type="KEYFRAME")
    strip = layer.strips[0]
    return strip.channelbag(slot, ensure=ensure)


def animation_fcurves(id_data) -> list:
    """The F-curves of the action assigned to an ID (object), [] without one.

    Layered actions: the channels of the ID's own slot. Legacy actions:
    `action.fcurves`.
    """
    anim = id_data.animation_data
    if anim is None or anim.action is None:
        return []
    action = anim.action
    if HAS_SLOTTED_ACTIONS and len(action.layers) > 0:
        bag = _channelbag(action, getattr(anim, "action_slot", None), ensure=False)
        return list(bag.fcurves) if bag is not None else []
    if hasattr(action, "fcurves"):
        return list(action.fcurves)
    return []


class ChannelWriter:
    """A new action assigned to one ID, with a way to add F-curves to it.

    new_fcurve(data_path, index, group) works on both action layouts; the
    group is dropped on 4.4 channelbags, whose `fcurves.new` lacks it until 5.0.
    """

    def __init__(self, id_data, action_name: str, id_type: str = "OBJECT"):
        anim = id_data.animation_data or id_data.animation_data_create()
        self.action = bpy.data.actions.new(action_name)
        self._fcurves = None
        if HAS_SLOTTED_ACTIONS:
            slot = self.action.slots.new(id_type, id_data.name)
            anim.action = self.action
            anim.action_slot = slot
            self._fcurves = _channelbag(self.action, slot, ensure=True).fcurves
        else:
            anim.action = self.action
            self._fcurves = self.action.fcurves

    def new_fcurve(self, data_path: str, index: int = 0, group: str = ""):
        if not HAS_SLOTTED_ACTIONS:
            return self._fcurves.new(data_path, index=index, action_group=group)
        try:
            return self._fcurves.new(data_path, index=index, group_name=group)
        except TypeError:  # 4.4: no group_name yet
            return self._fcurves.new(data_path, index=index)


def nla_in_use(id_data) -> bool:
    """Whether NLA tracks (unmuted, with strips) change what the action alone gives."""
    anim = id_data.animation_data
    if anim is None:
        return False
    for track in anim.nla_tracks:
        if not track.mute and len(track.strips) > 0:
            return True
    return False


def action_blend_is_plain(id_data) -> bool:
    """The active action replaces the property values at full influence."""
    anim = id_data.animation_data
    if anim is None:
        return True
    return anim.action_blend_type == "REPLACE" and abs(anim.action_influence - 1.0) < 1e-6


def context_override(**members):
    """A context manager overriding context members (scene, view_layer,
    active_object, ...) for operators called inside it."""
    return bpy.context.temp_override(**members)


def disable_constraint(constraint) -> None:
    """Turns a constraint off (`enabled` where it exists, the older `mute` otherwise)."""
    if _has_property(type(constraint), "enabled"):
        constraint.enabled = False
    else:
        constraint.mute = True
