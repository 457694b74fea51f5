"""Startup script for `qgis --code` (tests/test_gui_live.py): a live_mosaic run in the desktop while a
thread delivers photos into its folder, as the Processing dialog runs it (a QgsProcessingAlgRunnerTask in
the task manager). Records, while the task runs, the preview layers the plugin adds and refreshes, grabs
the window mid-flight, then writes a JSON report and quits.

Environment: UAVMOSAIC_PROBE_JSON (report), UAVMOSAIC_PROBE_DIR (screenshots) and UAVMOSAIC_PROBE_LIVE
(JSON: {"photos": folder, "inbox": folder, "output": mosaic.tif, "camera": camera.json, "interval": s}).
"""
import json
import os
import shutil
import threading
import time
import traceback

from qgis.core import (QgsApplication, QgsProcessingAlgRunnerTask, QgsProcessingContext, QgsProcessingFeedback,
                       QgsProject, QgsRasterLayer, QgsVectorLayer)
from qgis.PyQt.QtCore import QEventLoop, QTimer
from qgis.utils import iface

REPORT = os.environ["UAVMOSAIC_PROBE_JSON"]
SHOTS = os.environ["UAVMOSAIC_PROBE_DIR"]
RUN = json.loads(os.environ["UAVMOSAIC_PROBE_LIVE"])
found = {"errors": [], "samples": [], "progress": [], "delivered": 0, "log": []}
keep = {}  # the task, its feedback and timers must outlive this script's top level


class Feedback(QgsProcessingFeedback):
    """Records the progress texts (placed/skipped counts) the algorithm sets."""

    def setProgressText(self, text):  # noqa: N802
        found["progress"].append(text)
        super().setProgressText(text)


def save():
    with open(REPORT, "w", encoding="utf-8") as out:
        json.dump(found, out, indent=1)


def quit_qgis():
    save()
    QgsApplication.instance().exit(0)


def feed():
    """Deliver the photos as a downlink does (written as .part, renamed), one every `interval` s."""
    time.sleep(1.0)
    for name in sorted(os.listdir(RUN["photos"])):
        part = os.path.join(RUN["inbox"], name + ".part")
        shutil.copyfile(os.path.join(RUN["photos"], name), part)
        os.rename(part, os.path.join(RUN["inbox"], name))
        found["delivered"] += 1
        time.sleep(RUN["interval"])


def live_layers():
    project = QgsProject.instance()
    return ([l for l in project.mapLayersByName("Live preview") if isinstance(l, QgsRasterLayer)],
            [l for l in project.mapLayersByName("Live footprints") if isinstance(l, QgsVectorLayer)])


def wait_for_render(ms=8000):
    canvas = iface.mapCanvas()
    loop = QEventLoop()
    canvas.mapCanvasRefreshed.connect(loop.quit)
    QTimer.singleShot(ms, loop.quit)
    canvas.refresh()
    loop.exec_()
    canvas.mapCanvasRefreshed.disconnect(loop.quit)


def sample():
    """While the task runs: what the preview layers show; the screenshot once most photos are in."""
    try:
        if keep.get("done"):
            return
        if keep["task"].status() == keep["task"].Terminated:  # failed before it ran (no executed signal)
            finished(False, {})
            return
        rasters, vectors = live_layers()
        row = {"t": time.monotonic(), "delivered": found["delivered"], "rasters": len(rasters),
               "vectors": len(vectors), "task": int(keep["task"].status()), "task_progress": keep["task"].progress()}
        if rasters and vectors:
            raster, vector = rasters[0], vectors[0]
            ext = raster.extent()
            row.update(valid=raster.isValid() and vector.isValid(), area=ext.width() * ext.height(),
                       features=vector.featureCount(), crs=raster.crs().authid())
            if row["features"] >= RUN["shot_after"] and "shot" not in found:
                canvas = iface.mapCanvas()
                canvas.setExtent(canvas.mapSettings().layerExtentToOutputExtent(raster, ext).buffered(ext.width() * 0.1))
                wait_for_render()
                shot = os.path.join(SHOTS, "live_preview.png")
                iface.mainWindow().grab().save(shot)
                found["shot"] = {"path": shot, "features": row["features"], "delivered": found["delivered"],
                                 "t": time.monotonic()}
        found["samples"].append(row)
        save()
    except Exception:  # noqa: BLE001 (every failure must reach the report)
        found["errors"].append(traceback.format_exc())


def finished(ok, results):
    keep["done"] = True
    found["task_ok"] = bool(ok)
    found["results"] = {k: str(v) for k, v in (results or {}).items()}
    found["finished_t"] = time.monotonic()
    QTimer.singleShot(500, quit_qgis)


def start():
    """The live_mosaic task in the task manager (as the dialog starts it) and the feeder thread."""
    try:
        window = iface.mainWindow()
        window.move(0, 0)
        window.resize(1280, 900)
        QgsApplication.messageLog().messageReceived.connect(
            lambda message, tag, level: found["log"].append(f"{tag}: {message}"))
        alg = QgsApplication.processingRegistry().createAlgorithmById("uavmosaic:live_mosaic")
        context = QgsProcessingContext()
        context.setProject(QgsProject.instance())
        feedback = Feedback()
        params = {"INPUT": RUN["inbox"], "OUTPUT": RUN["output"], "CAMERA": RUN["camera"],
                  "IDLE_TIMEOUT": RUN["idle"], "REFINE_EVERY": 4}
        task = QgsProcessingAlgRunnerTask(alg, params, context, feedback)
        task.executed.connect(finished)
        timer = QTimer()
        timer.timeout.connect(sample)
        timer.start(400)
        keep.update(alg=alg, context=context, feedback=feedback, task=task, timer=timer,
                    feeder=threading.Thread(target=feed, daemon=True))
        QgsApplication.taskManager().addTask(task)
        keep["feeder"].start()
        QTimer.singleShot(int(RUN["timeout"] * 1000), quit_qgis)
    except Exception:  # noqa: BLE001
        found["errors"].append(traceback.format_exc())
        QTimer.singleShot(300, quit_qgis)


QTimer.singleShot(1500, start)
