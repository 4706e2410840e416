"""MediaPipe Pose's landmark indices that the arms are retargeted from (one list for everyone:
retargeting, the skeletal pipeline's checks, the skeleton drawing)."""
L_SHOULDER, R_SHOULDER, L_ELBOW, R_ELBOW, L_WRIST, R_WRIST = 11, 12, 13, 14, 15, 16
L_PINKY, R_PINKY, L_INDEX, R_INDEX = 17, 18, 19, 20
L_HIP, R_HIP = 23, 24
REQUIRED_LANDMARKS = (L_SHOULDER, R_SHOULDER, L_ELBOW, R_ELBOW, L_WRIST, R_WRIST, L_HIP, R_HIP)
# Rows fetched per frame: the eight needed, then the hands (pinky, index; left, right).
RETARGET_ROWS = [L_SHOULDER, R_SHOULDER, L_ELBOW, R_ELBOW, L_WRIST, R_WRIST, L_HIP, R_HIP,
         L_PINKY, L_INDEX, R_PINKY, R_INDEX]
