"""The physical camera around the pinhole model: its lens and the hands that hold it.

- ``lens.py`` — :class:`Lens`: focal length (mm) on a sensor with a sensor fit, f-stop,
  and focus (a fixed distance, or auto-focus on a scene point), recorded per step and
  per frame for hand-off to other tools;
- ``shake.py`` — :class:`Shake`: seeded handheld noise and impulses, a camera-frame
  offset applied to the *rendered* camera only (the servo never sees it);
- ``rendered.py`` — :func:`rendered_camera`: the camera of each output frame (the clean
  pose sampled from the trajectory, the shake on top, the lens), which the frames and
  the ``camera_rendered.csv`` hand-off read.

Pure numpy; no I/O.
"""
