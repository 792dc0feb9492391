"""MediaPipe Holistic's shoulder and face points on a rendered frame of the avatar, as JSON
(pixels): the second step of `cargo run -p signpack --example avatar_landmarks` (see there).
Needs `pip install "mediapipe==0.10.21"` (Python 3.11)."""
import json
import sys

import cv2
import mediapipe as mp

image = cv2.imread(sys.argv[1])
height, width = image.shape[:2]
with mp.solutions.holistic.Holistic(static_image_mode=True, model_complexity=1) as holistic:
    found = holistic.process(cv2.cvtColor(image, cv2.COLOR_BGR2RGB))
if not found.pose_landmarks or not found.face_landmarks:
    sys.exit("no person found in " + sys.argv[1])
out = {}
body = mp.solutions.pose.PoseLandmark
for name in ["LEFT_SHOULDER", "RIGHT_SHOULDER"]:
    p = found.pose_landmarks.landmark[getattr(body, name)]
    out[name] = [p.x * width, p.y * height]
for k in [10, 152, 13, 14, 33, 133, 263, 362]:
    p = found.face_landmarks.landmark[k]
    out[f"face{k}"] = [p.x * width, p.y * height]
print(json.dumps(out))
