<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.handguide.HandGuide</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>HandGuide</name>
  <summary>Sensorless hand guidance of industrial robots</summary>
  <summary xml:lang="de">Sensorlose Handführung von Industrierobotern</summary>
  <description>
    <p>
      HandGuide pushes and pulls the links of a robot hologram with tracked hands or the mouse:
      each hand motion is decomposed into joint rotations down the kinematic chain, so the
      robot needs no force sensor. The end effector can also be dragged as a sphere.
    </p>
    <p>
      The desktop app shows the robot posed live in a 3D view with the spatial scan of its cell,
      its active zones and the registration seed, and drives the simulated KUKA KR 5 arc or a
      real robot through KUKA RSI.
    </p>
    <p>
      A cell file keeps a whole robot cell: the model, the robot link and headset settings, the
      accepted registration and the taught trajectories. The interface is in English and German.
    </p>
  </description>
  <launchable type="desktop-id">handguide.desktop</launchable>
  <provides>
    <binary>handguide</binary>
    <binary>handguide-cli</binary>
    <mediatype>application/x-handguide-cell</mediatype>
  </provides>
  <categories>
    <category>Science</category>
    <category>Robotics</category>
  </categories>
  <releases>
    <release version="0.1.0" date="2024-12-12"/>
  </releases>
  <content_rating type="oars-1.1"/>
</component>
