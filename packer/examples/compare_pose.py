"""The avatar's frames beside the same frames with the source's landmarks drawn over them.

After `signrt play --headless --out FRAMES/ --fps FPS WORD` on an archive built from `WORD.pose`:

    python packer/examples/compare_pose.py WORD.pose FRAMES/ OUT/ FPS

writes OUT/cmpNNNNN.png: the avatar's frame | the frame with the signer's arms (green), hands (orange)
and face mesh (blue) mapped by the shoulders into the avatar's front view. Where a landmark model
sees the avatar's shoulders: 91 % of the joints' distance from the midline, the joints projecting
at ORIGIN +- JOINT_HALF_WIDTH_PX in the player's default 480x800 front view (see
packer/src/import/pose_solve/avatar.rs). Needs pose-format (`pip install pose-format`) and OpenCV.
"""
import glob
import os
import sys

import cv2
import numpy as np
from pose_format import Pose

ORIGIN = (240.0, 370.7)
JOINT_HALF_WIDTH_PX = 123.05
UNIT_PX = 2 * JOINT_HALF_WIDTH_PX * 0.91

pose_path, frames_dir, out_dir, fps_out = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
pose = Pose.read(open(pose_path, "rb").read())
components = {c.name: c for c in pose.header.components}


def index(component, point):
    offset = 0
    for c in pose.header.components:
        if c.name == component:
            return offset + c.points.index(point)
        offset += len(c.points)
    raise KeyError(component)


data = np.asarray(pose.body.data[:, 0].filled(0), float)
confidence = np.asarray(pose.body.confidence[:, 0], float)
LS, RS = index("POSE_LANDMARKS", "LEFT_SHOULDER"), index("POSE_LANDMARKS", "RIGHT_SHOULDER")
arms = [index("POSE_LANDMARKS", n) for n in
        ["LEFT_SHOULDER", "LEFT_ELBOW", "LEFT_WRIST", "RIGHT_SHOULDER", "RIGHT_ELBOW", "RIGHT_WRIST"]]
hands = [list(range(index(c, "WRIST"), index(c, "WRIST") + 21))
         for c in ["LEFT_HAND_LANDMARKS", "RIGHT_HAND_LANDMARKS"] if c in components]
face = [index("FACE_LANDMARKS", n) for n in components["FACE_LANDMARKS"].points] \
    if "FACE_LANDMARKS" in components else []
widths = [np.linalg.norm(data[f, LS, :2] - data[f, RS, :2]) for f in range(len(data)) if confidence[f, LS] > 0]
unit = float(np.median(widths))


def picture(point, f):
    """A source point of frame f in the avatar's picture, through the front view."""
    left, right = data[f, LS, :2], data[f, RS, :2]
    x = (left - right) / np.linalg.norm(left - right)
    up = np.array([x[1], -x[0]])
    d = point[:2] - (left + right) / 2
    return int(ORIGIN[0] + d @ x / unit * UNIT_PX), int(ORIGIN[1] - d @ up / unit * UNIT_PX)


os.makedirs(out_dir, exist_ok=True)
for k, png in enumerate(sorted(glob.glob(os.path.join(frames_dir, "*.png")))):
    image = cv2.imread(png)
    over = image.copy()
    f = min(int(round(k / fps_out * pose.body.fps)), len(data) - 1)
    points = lambda ids: [picture(data[f, i], f) for i in ids]
    a = points(arms)
    for chain in (a[0:3], a[3:6]):
        for u, v in zip(chain, chain[1:]):
            cv2.line(over, u, v, (0, 200, 0), 2)
    for hand in hands:
        if confidence[f, hand[0]] > 0:
            q = points(hand)
            for base in (1, 5, 9, 13, 17):
                chain = [q[0]] + q[base:base + 4]
                for u, v in zip(chain, chain[1:]):
                    cv2.line(over, u, v, (0, 140, 255), 1)
    for q in points(face):
        cv2.circle(over, q, 1, (255, 80, 0), -1)
    cv2.putText(over, f"source frame {f}", (5, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1)
    cv2.imwrite(os.path.join(out_dir, f"cmp{k:05d}.png"), np.hstack([image, over]))
