"""The server and the client token live in the add-on's preferences (Blender's
userpref.blend), never in a .blend that gets shared: a scene file handed to a colleague
or to the farm carries no secret."""

import os

import bpy


class PhotonfarmPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    server_url: bpy.props.StringProperty(
        name="Server", default="http://127.0.0.1:8080",
        description="photonfarm server URL (photonfarm-server or `photonfarm serve`)")
    token: bpy.props.StringProperty(
        name="Client token", subtype="PASSWORD", default="",
        description="a client token of the server (--client-token); empty takes $PHOTONFARM_CLIENT_TOKEN")
    confirm_warnings: bpy.props.BoolProperty(
        name="Ask before submitting a scene with warnings", default=True,
        description="show what the exporter or photonfarm will not carry and wait for Submit Anyway")

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "server_url")
        layout.prop(self, "token")
        layout.prop(self, "confirm_warnings")


def get(context=None):
    context = context or bpy.context
    return context.preferences.addons[__package__].preferences


def token(prefs):
    return prefs.token or os.environ.get("PHOTONFARM_CLIENT_TOKEN", "")
