# SMPL-skeleton BVH (e.g. AIST++ template_smpl24.bvh: 22 joints Hips..RightHand, metres, Y up,
# 60 fps) -> SMPL-22 at 30 fps. One BVH joint per SMPL joint, no midpoints; toes = SMPL feet.
joints:
  - Hips            # 0 pelvis
  - LeftUpLeg       # 1 L_hip
  - RightUpLeg      # 2 R_hip
  - Spine           # 3 spine1
  - LeftLeg         # 4 L_knee
  - RightLeg        # 5 R_knee
  - Spine1          # 6 spine2
  - LeftFoot        # 7 L_ankle
  - RightFoot       # 8 R_ankle
  - Spine2          # 9 spine3
  - LeftToe         # 10 L_foot
  - RightToe        # 11 R_foot
  - Neck            # 12 neck
  - LeftShoulder    # 13 L_collar
  - RightShoulder   # 14 R_collar
  - Head            # 15 head
  - LeftArm         # 16 L_shoulder
  - RightArm        # 17 R_shoulder
  - LeftForeArm     # 18 L_elbow
  - RightForeArm    # 19 R_elbow
  - LeftHand        # 20 L_wrist
  - RightHand       # 21 R_wrist
unit_scale: 1.0
fps: 30
skip_first_frame: false
