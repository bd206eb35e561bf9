# yaml-language-server: $schema=../schemas/scene.schema.json
# Figure 10 of Marchand & Courty (2000): a sphere lit by one point light, nothing else.
# The sphere-light axis runs along world +x at the sphere's height; a camera 2.5 m from
# the sphere on that axis sits 1 m in front of the light and sees the lit hemisphere.
# Matte material (roughness 1, not metallic): the shading is close to Lambertian, so it
# belongs to the surface, as the lighting costs assume.
objects:
  - name: ball
    shape: {kind: sphere, radius: 0.3}
    pose: {position: [0.0, 0.0, 1.0]}
    material: {color: [0.8, 0.8, 0.8], roughness: 1.0, metallic: 0.0}
lights:
  - {kind: point, position: [3.5, 0.0, 1.0], intensity: 30.0}
ambient: [0.02, 0.02, 0.02]
