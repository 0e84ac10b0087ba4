<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de" sourcelanguage="en">
<context>
    <name>SessionController</name>
    <message>
        <source>disconnected</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>waiting for the robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>connected</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>connection lost</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>fault</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>hg::ConnectionsPanel</name>
    <message>
        <source>disconnected</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>waiting for the robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>connected</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>connection lost</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>fault</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Connect Simulated Robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Disconnect</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Serve KUKA RSI</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>RSI address:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>RSI port:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>KUKA RSI: not part of this build yet.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Headset</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>The headset server is not part of this build yet; teleoperate with the mouse in the 3D view.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; — %2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No robot link.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 cycles, %2 rejected targets, %3 losses, %4
latency p50 %5 µs, p99 %6 µs</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>moving</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>at rest</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>hg::GuidancePanel</name>
    <message>
        <source>Link push/pull</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>End-effector drag</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Push/pull: press on a link and drag it. End-effector drag: drag the sphere at the tool, or its rings to rotate it.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Motion scaling factor K (paper Eq. 4)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Inflation of each link&apos;s convex hull into its active zone</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source> mm/s</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>off</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>TCP speed cap while guiding (ISO 10218 reduced speed: 250 mm/s)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Mode:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Gain K:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Zone factor:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>TCP speed cap:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Hand filter</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>One Euro filter</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source> Hz</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source> mm</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>A larger jump between two hand frames is ignored as a glitch</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Min. cutoff:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Beta:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Deadband:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Max. jump:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Last frame</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Nothing held.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Held %1: hand frame ignored (%2).</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>jump too large</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>not finite</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Holding %1.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>none</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Held %1 — moved: %2; clamped: %3; skipped: %4; residual %5 mm</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>reached</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>out of reach: nearest pose taken</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>moving</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>, near a singularity (damped)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>End-effector drag: %1 (error %2 mm, %3°; %4)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>closed form</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>damped least squares</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>hg::JointBars</name>
    <message>
        <source>Last guidance frame per joint: outline = requested step, fill = applied step (green moved, red clamped at a limit, grey skipped: hand on the axis)</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>hg::MainWindow</name>
    <message>
        <source>No robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1: disconnected</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1: waiting</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1: moving</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1: at rest</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1: LOST</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1: FAULT</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>HandGuide</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>HandGuide — %1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 fps</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>3D view unavailable: %1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Guidance</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Registration</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Trajectories</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Connections</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Log</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Stop All Motion</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Stop all motion now (Esc)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open &amp;Model…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open Robot Model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Robot descriptions (*.urdf *.xacro);;All files (*)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open S&amp;can…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Ctrl+Shift+O</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open Spatial Scan</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Scans (*.ply *.pcd *.obj *.stl);;All files (*)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Save Screens&amp;hot…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Ctrl+Shift+S</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Save Screenshot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>PNG images (*.png)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Home</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Ctrl+H</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Connect &amp;Simulated Robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Disconnect Robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Fit View</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>F</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>F&amp;ront View</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Side View</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>3</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Top View</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>7</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Active &amp;Zones</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Z</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>S&amp;can</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>S</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Grid</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>G</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Seed &amp;Cube</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Hand &amp;Tracer</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Link &amp;Push/Pull</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Ctrl+1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;End-Effector Drag</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Ctrl+2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;About HandGuide</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>About HandGuide</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&lt;b&gt;HandGuide&lt;/b&gt; %1&lt;br&gt;Sensorless hand guidance of industrial robots.&lt;br&gt;3D view: %2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Recent Models</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Recent Scans</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Panels</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Guidance</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Safety</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Main</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Cannot load the scan: %1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Mode: end-effector drag</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Mode: link push/pull</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Scan: %1 (%2 points)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No scan loaded</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>hg::RegistrationPanel</name>
    <message>
        <source>X:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Y:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Z:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Yaw:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source> mm</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>°</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Seed pose (world frame)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Place the seed cube on the robot base in the scan: it is the initial guess for registration. Drag its arrows or ring in the 3D view.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Robot placement (T_world_base)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Display scale of the robot hologram for teleoperation; hand motion is scaled back into the robot&apos;s own size</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Display scale:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Place Robot at Seed</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Automatic registration (ICP against the scan) is not part of this build yet: place the robot by hand or at the seed.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No scan loaded.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Scan: %1 — %2 %3</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>vertices</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>points</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>hg::RobotPanel</name>
    <message>
        <source>Model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Load Model…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open a URDF or xacro robot description</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>folders separated by &apos;:&apos;</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Where package:// URIs and $(find) look, before ROS_PACKAGE_PATH and the model&apos;s own package</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Package paths:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Joints (commanded / measured)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Home</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Move to the home position (KUKA home 0, −90, 90, 0, 90, 0° on the KR 5)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Tool pose in the robot base frame: X Y Z in mm, A B C in degrees (KUKA Z-Y-X Euler angles)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open Robot Model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Robot descriptions (*.urdf *.xacro *.urdf.xacro);;All files (*)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No robot model loaded.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; — %2 joints&lt;br&gt;&lt;small&gt;%3&lt;/small&gt;</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source> mm</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>°</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Measured by the robot link</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Tool (%1): X %2  Y %3  Z %4 mm
A %5  B %6  C %7°</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>hg::SessionController</name>
    <message>
        <source>Cannot load %1: %2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Loaded %1 (%2 joints) from %3</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No robot model is loaded.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Simulated robot: %1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Simulated robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Connected the simulated robot.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>KUKA RSI: %1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>KUKA RSI %1:%2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Serving KUKA RSI on %1:%2.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>the KUKA RSI link is not part of this build yet; use the simulated robot (sim)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Disconnected the robot.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No robot</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Cannot load the scan: %1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Loaded scan %1: %2 %3</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>vertices</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>points</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Moving home.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Stop: all motion halted.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>error: </source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>warning: </source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Robot link: %1%2</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>hg::TrajectoriesPanel</name>
    <message>
        <source>No trajectories. Recording, editing and replay of taught trajectories are not part of this build yet.</source>
        <translation type="unfinished"></translation>
    </message>
</context>
</TS>
