# yaml-language-server: $schema=../schemas/shot.schema.json
# A handheld pan with a physical lens: the operator stands and pans to keep the walker's
# head above the centre of a 35 mm full-frame lens at f/2.8, auto-focused on the head.
# The hands shake the rendered camera (seeded noise, and a bump at 2.5 s when the
# operator is jostled); the servo never sees the shake, so trajectory.csv and the plots
# show the clean pan and camera_rendered.csv the shaken camera of every frame.
name: handheld_lens
scene: ../scenes/room_walk.yaml
camera:
  resolution: [640, 480]
  position: [0.0, -3.0, 1.6]
  look_at: [-1.5, 1.0, 1.2]
  lens:
    focal_length: 35                 # mm: a vertical fov of 2 atan(24 / 70) = 37.8 degrees
    sensor: full_frame               # 36 x 24 mm; a 4:3 frame fills its height
    f_stop: 2.8
    focus: {target: walker.head}     # auto-focus: the head's depth, every step and frame
  shake:
    seed: 7
    translation: {amplitude: [0.004, 0.003, 0.002], frequency: 1.2}   # m RMS, Hz
    rotation: {amplitude: [0.25, 0.35, 0.15], frequency: 1.8}         # degrees RMS, Hz
    impulses:
      - {t: 2.5, rotation: [1.5, -0.8, 1.0], translation: [0.0, 0.01, 0.0], decay: 0.25, frequency: 3.0}
timing: {duration: 4.0, dt: 0.01, fps: 25}
move:
  kind: pan
  subjects: [walker.head]
  at: [[0.5, 0.4]]
control:
  gain: 3.0
  feedforward: 1.0
  max_angular: 60
