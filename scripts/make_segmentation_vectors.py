#!/usr/bin/python3
"""Write the segmentation test vectors (test/fixtures/segmentation/*.png) from the scenes of
test/fixtures/segmentation/vectors.yaml. The images are the vectors: onboard_detector's
segment (C++, gtest) and tello_bridge's detect_blobs (Python, pytest) must find in each PNG
exactly the blobs the YAML lists, worked out by hand from the rectangles: a filled w x h
rectangle at (x, y) is a contour of area (w - 1)(h - 1) with its centroid at
(x + (w - 1) / 2, y + (h - 1) / 2).
Usage: /usr/bin/python3 scripts/make_segmentation_vectors.py"""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import yaml

HERE = Path(__file__).resolve().parents[1] / "test" / "fixtures" / "segmentation"


def render(scene: dict) -> np.ndarray:
    width, height = scene["size"]
    image = np.full((height, width, 3), scene["background"], np.uint8)
    for x, y, w, h, bgr in scene["rectangles"]:
        image[y:y + h, x:x + w] = bgr
    if "tint" in scene:  # a dim, warm room: each channel scaled, truncated as uint8
        image = (image.astype(np.float64) * np.array(scene["tint"])).astype(np.uint8)
    return image


def main() -> None:
    vectors = yaml.safe_load((HERE / "vectors.yaml").read_text())
    for case in vectors["cases"]:
        if "scene" not in case:  # another case on an image written above
            continue
        cv2.imwrite(str(HERE / case["image"]), render(case["scene"]))
        print(f"wrote {case['image']}")


if __name__ == "__main__":
    main()
