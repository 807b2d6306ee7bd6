"""Packs the add-on (clients/blender/photonfarm) into the zip Blender installs:
Preferences > Get Extensions > Install from Disk (4.2 and later; blender_manifest.toml)
or Preferences > Add-ons > Install legacy add-on (bl_info). One top folder, photonfarm/,
which both accept. The same sources give the same bytes.

usage: python3 clients/blender/build_zip.py OUT.zip"""

import os
import sys
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join(HERE, "photonfarm")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    names = sorted(n for n in os.listdir(PACKAGE) if n.endswith((".py", ".toml")))
    with zipfile.ZipFile(out + ".part", "w", zipfile.ZIP_DEFLATED) as z:
        for name in names:
            info = zipfile.ZipInfo("photonfarm/" + name, date_time=(2024, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            with open(os.path.join(PACKAGE, name), "rb") as f:
                z.writestr(info, f.read())
    os.replace(out + ".part", out)
    print(out)


if __name__ == "__main__":
    main()
