import shutil
from pathlib import Path

from setuptools import find_packages, setup

package_name = "hexa_panel"
HERE = Path(__file__).resolve().parent
# the plotting library, from the npm registry (web/package-lock.json; `npm ci` in web/, which make setup runs):
# copied into the package, so an installed panel loads nothing from the internet
VENDOR = {HERE / "web/node_modules/uplot/dist/uPlot.iife.min.js": "uPlot.iife.min.js",
          HERE / "web/node_modules/uplot/dist/uPlot.min.css": "uPlot.min.css"}
target = HERE / package_name / "static" / "vendor"
target.mkdir(parents=True, exist_ok=True)
for src, name in VENDOR.items():
    if not src.is_file():
        raise SystemExit(f"{src} is missing: run `npm ci` in {HERE / 'web'} first (make setup does)")
    shutil.copyfile(src, target / name)

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["static/*.html", "static/*.js", "static/*.css", "static/vendor/*"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/foxglove", ["foxglove/hexa_layout.json"]),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="hexa maintainers",
    maintainer_email="hexa@example.org",
    description=open("package.xml").read().split("<description>")[1].split("</description>")[0],
    license="Apache-2.0",
    entry_points={"console_scripts": ["panel_node = hexa_panel.panel_node:main",
                                      "foxglove_node = hexa_panel.foxglove_node:main"]},
)
