# yaml-language-server: $schema=../schemas/shot.schema.json
# A focus pull between two people: a tripod pans to hold Ben (far, right) at 70 % of
# the frame's width, Ann (near) on the left, through an 85 mm lens at f/1.8. The focus
# starts on Ann's head and at 1 s is pulled to Ben's over 1.5 s, so the frames go from
# a sharp Ann before a soft Ben to a soft Ann before a sharp Ben
# (docs/depth_of_field.md).
name: focus_pull
scene: ../scenes/focus_pull.yaml
camera:
  resolution: [640, 480]
  position: [0.0, -4.5, 1.6]
  look_at: [0.4, 1.5, 1.5]
  lens:
    focal_length: 85                 # mm on full frame: a vertical fov of 16 degrees
    sensor: full_frame
    f_stop: 1.8                      # circles of about 10 px at 640x480 (docs/depth_of_field.md)
    focus:
      target: ann.head
      pull: {to: ben.head, at: 1.0, over: 1.5}
timing: {duration: 3.0, dt: 0.01, fps: 25}
move:
  kind: pan
  subjects: [ben.head]
  at: [[0.7, 0.42]]
control:
  gain: 3.0
