<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de" sourcelanguage="en">
<context>
    <name>hg::AutosaveRecoveryDialog</name>
    <message>
        <source>%1 — cannot be recovered: %2</source>
        <translation>%1 — nicht wiederherstellbar: %2</translation>
    </message>
    <message>
        <source>%1 — %2 waypoints, %3, not saved</source>
        <translation>%1 — %2 Wegpunkte, %3, nicht gespeichert</translation>
    </message>
    <message>
        <source>%1 — %2 waypoints, %3, interrupted</source>
        <translation>%1 — %2 Wegpunkte, %3, unterbrochen</translation>
    </message>
    <message>
        <source>Recover Recordings</source>
        <translation>Aufnahmen wiederherstellen</translation>
    </message>
    <message>
        <source>HandGuide did not close normally. These recordings were not saved:</source>
        <translation>HandGuide wurde nicht normal beendet. Diese Aufnahmen wurden nicht gespeichert:</translation>
    </message>
    <message>
        <source>Recover</source>
        <translation>Wiederherstellen</translation>
    </message>
    <message>
        <source>Open the checked recordings as unsaved trajectories</source>
        <translation>Die markierten Aufnahmen als ungespeicherte Bahnen öffnen</translation>
    </message>
    <message>
        <source>Delete</source>
        <translation>Löschen</translation>
    </message>
    <message>
        <source>Delete the checked recordings for good</source>
        <translation>Die markierten Aufnahmen endgültig löschen</translation>
    </message>
    <message>
        <source>Later</source>
        <translation>Später</translation>
    </message>
    <message>
        <source>Keep them all and ask again at the next start</source>
        <translation>Alle behalten und beim nächsten Start erneut fragen</translation>
    </message>
    <message>
        <source>Delete Recordings</source>
        <translation>Aufnahmen löschen</translation>
    </message>
    <message numerus="yes">
        <source>Delete %n checked recording(s)? This cannot be undone.</source>
        <translation>
            <numerusform>%n markierte Aufnahme löschen? Das lässt sich nicht rückgängig machen.</numerusform>
            <numerusform>%n markierte Aufnahmen löschen? Das lässt sich nicht rückgängig machen.</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>hg::CollisionAdapter</name>
    <message>
        <source>Collision checking on.</source>
        <translation>Kollisionsprüfung ein.</translation>
    </message>
    <message>
        <source>Collision checking off.</source>
        <translation>Kollisionsprüfung aus.</translation>
    </message>
    <message>
        <source>Per-cycle scan check on (%1 cm field).</source>
        <translation>Scan-Prüfung in jedem Zyklus aktiv (%1-cm-Distanzfeld).</translation>
    </message>
    <message>
        <source>Per-cycle scan check not built: %1</source>
        <translation>Scan-Prüfung in jedem Zyklus nicht aufgebaut: %1</translation>
    </message>
    <message>
        <source>Collision checking: %1</source>
        <translation>Kollisionsprüfung: %1</translation>
    </message>
    <message>
        <source>Collision checking against the scan (%1 points): motion slows near it and stops short of it.</source>
        <translation>Kollisionsprüfung gegen den Scan (%1 Punkte): Bewegungen werden in seiner Nähe langsamer und halten vor ihm an.</translation>
    </message>
</context>
<context>
    <name>hg::ConnectionsPanel</name>
    <message>
        <source>disconnected</source>
        <translation>getrennt</translation>
    </message>
    <message>
        <source>waiting for the robot</source>
        <translation>wartet auf den Roboter</translation>
    </message>
    <message>
        <source>connected</source>
        <translation>verbunden</translation>
    </message>
    <message>
        <source>connection lost</source>
        <translation>Verbindung verloren</translation>
    </message>
    <message>
        <source>fault</source>
        <translation>Fehler</translation>
    </message>
    <message>
        <source>Robot</source>
        <translation>Roboter</translation>
    </message>
    <message>
        <source>Connect Simulated Robot</source>
        <translation>Simulierten Roboter verbinden</translation>
    </message>
    <message>
        <source>Disconnect</source>
        <translation>Trennen</translation>
    </message>
    <message>
        <source>Serve KUKA RSI</source>
        <translation>KUKA RSI bereitstellen</translation>
    </message>
    <message>
        <source>RSI address:</source>
        <translation>RSI-Adresse:</translation>
    </message>
    <message>
        <source>RSI port:</source>
        <translation>RSI-Port:</translation>
    </message>
    <message>
        <source>Headset</source>
        <translation>Headset</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; — %2</source>
        <translation>&lt;b&gt;%1&lt;/b&gt; — %2</translation>
    </message>
    <message>
        <source>No robot link.</source>
        <translation>Keine Roboterverbindung.</translation>
    </message>
    <message>
        <source>%1 cycles, %2 rejected targets, %3 losses, %4
latency p50 %5 µs, p99 %6 µs</source>
        <translation>%1 Zyklen, %2 abgewiesene Ziele, %3 Verbindungsverluste, %4
Latenz p50 %5 µs, p99 %6 µs</translation>
    </message>
    <message>
        <source>moving</source>
        <translation>in Bewegung</translation>
    </message>
    <message>
        <source>at rest</source>
        <translation>in Ruhe</translation>
    </message>
    <message>
        <source>The address of this machine&apos;s interface the controller sends to</source>
        <translation>Die Adresse der Schnittstelle dieses Rechners, an die die Steuerung sendet</translation>
    </message>
    <message>
        <source>4 ms (KR C4)</source>
        <translation>4 ms (KR C4)</translation>
    </message>
    <message>
        <source>12 ms (KR C2)</source>
        <translation>12 ms (KR C2)</translation>
    </message>
    <message>
        <source>The controller&apos;s RSI cycle; an answer later than that is a late packet</source>
        <translation>Der RSI-Takt der Steuerung; eine spätere Antwort ist ein verspätetes Paket</translation>
    </message>
    <message>
        <source>The late answers the controller tolerates before it stops RSI (its configuration&apos;s limit)</source>
        <translation>Die verspäteten Antworten, die die Steuerung toleriert, bevor sie RSI beendet (die Grenze ihrer Konfiguration)</translation>
    </message>
    <message>
        <source>RSI cycle:</source>
        <translation>RSI-Takt:</translation>
    </message>
    <message>
        <source>Late packets tolerated:</source>
        <translation>Tolerierte verspätete Pakete:</translation>
    </message>
    <message>
        <source>The address the headset server binds: 127.0.0.1 for this machine only; a LAN address (or 0.0.0.0) serves headsets on the network over TLS</source>
        <translation>Die Adresse, an die sich der Headset-Server bindet: 127.0.0.1 nur für diesen Rechner; eine LAN-Adresse (oder 0.0.0.0) bedient Headsets im Netzwerk über TLS</translation>
    </message>
    <message>
        <source>The pairing token a headset presents; kept in %1</source>
        <translation>Das Kopplungstoken, das ein Headset vorlegt; gespeichert in %1</translation>
    </message>
    <message>
        <source>Copy</source>
        <translation>Kopieren</translation>
    </message>
    <message>
        <source>Copy the pairing token to the clipboard</source>
        <translation>Das Kopplungstoken in die Zwischenablage kopieren</translation>
    </message>
    <message>
        <source>New Token</source>
        <translation>Neues Token</translation>
    </message>
    <message>
        <source>Replace the pairing token; paired headsets must pair again</source>
        <translation>Das Kopplungstoken ersetzen; gekoppelte Headsets müssen sich neu koppeln</translation>
    </message>
    <message>
        <source>Start Server</source>
        <translation>Server starten</translation>
    </message>
    <message>
        <source>version %1</source>
        <translation>Version %1</translation>
    </message>
    <message>
        <source>Copy Link</source>
        <translation>Link kopieren</translation>
    </message>
    <message>
        <source>Copy the pairing link (the page with the token) to the clipboard</source>
        <translation>Den Kopplungslink (die Seite mit dem Token) in die Zwischenablage kopieren</translation>
    </message>
    <message>
        <source>Scan with the headset to open the web client already paired</source>
        <translation>Mit dem Headset scannen, um den Web-Client bereits gekoppelt zu öffnen</translation>
    </message>
    <message>
        <source>Address</source>
        <translation>Adresse</translation>
    </message>
    <message>
        <source>Device</source>
        <translation>Gerät</translation>
    </message>
    <message>
        <source>Role</source>
        <translation>Rolle</translation>
    </message>
    <message>
        <source>Bind address:</source>
        <translation>Bindeadresse:</translation>
    </message>
    <message>
        <source>Port:</source>
        <translation>Port:</translation>
    </message>
    <message>
        <source>Token:</source>
        <translation>Token:</translation>
    </message>
    <message>
        <source>URL:</source>
        <translation>URL:</translation>
    </message>
    <message>
        <source>Pairing link:</source>
        <translation>Kopplungslink:</translation>
    </message>
    <message>
        <source>TLS fingerprint:</source>
        <translation>TLS-Fingerabdruck:</translation>
    </message>
    <message>
        <source>Protocol:</source>
        <translation>Protokoll:</translation>
    </message>
    <message>
        <source>Controller:</source>
        <translation>Steuernd:</translation>
    </message>
    <message>
        <source>Cannot make a new pairing token: %1</source>
        <translation>Kein neues Kopplungstoken möglich: %1</translation>
    </message>
    <message>
        <source>%1, moving</source>
        <translation>%1, in Bewegung</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>Stop Server</source>
        <translation>Server stoppen</translation>
    </message>
    <message>
        <source>not serving</source>
        <translation>nicht aktiv</translation>
    </message>
    <message>
        <source>Cannot draw the pairing QR code: %1</source>
        <translation>Der Kopplungs-QR-Code kann nicht erzeugt werden: %1</translation>
    </message>
    <message>
        <source>none (loopback, no TLS)</source>
        <translation>keiner (Loopback, kein TLS)</translation>
    </message>
    <message>
        <source>pairing</source>
        <translation>koppelt</translation>
    </message>
    <message>
        <source>controls</source>
        <translation>steuert</translation>
    </message>
    <message>
        <source>control</source>
        <translation>Steuerung</translation>
    </message>
    <message>
        <source>observes</source>
        <translation>beobachtet</translation>
    </message>
    <message>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <source>headset %1 (%2, %3)</source>
        <translation>Headset %1 (%2, %3)</translation>
    </message>
    <message>
        <source>the mouse</source>
        <translation>die Maus</translation>
    </message>
    <message>
        <source>Controller Files…</source>
        <translation>Steuerungsdateien…</translation>
    </message>
    <message>
        <source>Write the KUKA controller&apos;s RSI files for these settings: the ETHERNET configuration, the RSI context, the KRL program and INSTALL.txt</source>
        <translation>Die RSI-Dateien der KUKA-Steuerung für diese Einstellungen schreiben: die ETHERNET-Konfiguration, den RSI-Kontext, das KRL-Programm und INSTALL.txt</translation>
    </message>
</context>
<context>
    <name>hg::ControllerFilesDialog</name>
    <message>
        <source>KUKA Controller Files</source>
        <translation>KUKA-Steuerungsdateien</translation>
    </message>
    <message>
        <source>The files a KR C4 needs to be guided by HandGuide over RSI: the ETHERNET configuration, the RSI context, the KRL program and INSTALL.txt, which says where each file goes.</source>
        <translation>Die Dateien, die eine KR C4 braucht, um von HandGuide über RSI geführt zu werden: die ETHERNET-Konfiguration, der RSI-Kontext, das KRL-Programm und INSTALL.txt, das sagt, wohin jede Datei gehört.</translation>
    </message>
    <message>
        <source>This PC&apos;s address on the RSI network: the controller sends its packets there (IP_NUMBER)</source>
        <translation>Die Adresse dieses PCs im RSI-Netz: Die Steuerung sendet ihre Pakete dorthin (IP_NUMBER)</translation>
    </message>
    <message>
        <source>The UDP port the RSI server listens on (PORT)</source>
        <translation>Der UDP-Port, auf dem der RSI-Server lauscht (PORT)</translation>
    </message>
    <message>
        <source>RSI 4.x (KSS 8.5 and later)</source>
        <translation>RSI 4.x (KSS 8.5 und neuer)</translation>
    </message>
    <message>
        <source>RSI 3.x (KSS 8.2, 8.3)</source>
        <translation>RSI 3.x (KSS 8.2, 8.3)</translation>
    </message>
    <message>
        <source>4 ms (#IPO_FAST)</source>
        <translation>4 ms (#IPO_FAST)</translation>
    </message>
    <message>
        <source>12 ms (#IPO)</source>
        <translation>12 ms (#IPO)</translation>
    </message>
    <message>
        <source>PC address:</source>
        <translation>PC-Adresse:</translation>
    </message>
    <message>
        <source>Port:</source>
        <translation>Port:</translation>
    </message>
    <message>
        <source>RSI version:</source>
        <translation>RSI-Version:</translation>
    </message>
    <message>
        <source>Cycle:</source>
        <translation>Takt:</translation>
    </message>
    <message>
        <source> °</source>
        <translation> °</translation>
    </message>
    <message>
        <source>Start %1:</source>
        <translation>Start %1:</translation>
    </message>
    <message>
        <source>the folder to write the files to</source>
        <translation>der Ordner, in den die Dateien geschrieben werden</translation>
    </message>
    <message>
        <source>Choose…</source>
        <translation>Auswählen…</translation>
    </message>
    <message>
        <source>Output folder:</source>
        <translation>Zielordner:</translation>
    </message>
    <message>
        <source>Write Files</source>
        <translation>Dateien schreiben</translation>
    </message>
    <message>
        <source>Open Folder</source>
        <translation>Ordner öffnen</translation>
    </message>
    <message>
        <source>Folder for the Controller Files</source>
        <translation>Ordner für die Steuerungsdateien</translation>
    </message>
    <message>
        <source>Open a robot model first.</source>
        <translation>Zuerst ein Robotermodell öffnen.</translation>
    </message>
    <message>
        <source>Choose the output folder.</source>
        <translation>Den Zielordner auswählen.</translation>
    </message>
    <message numerus="yes">
        <source>Wrote %n file(s) to %1:
%2

Read %3 first: it says where each file goes on the controller and how to start HandGuide for it.</source>
        <translation>
            <numerusform>%n Datei nach %1 geschrieben:
%2

Zuerst %3 lesen: Dort steht, wohin jede Datei auf der Steuerung gehört und wie HandGuide dafür gestartet wird.</numerusform>
            <numerusform>%n Dateien nach %1 geschrieben:
%2

Zuerst %3 lesen: Dort steht, wohin jede Datei auf der Steuerung gehört und wie HandGuide dafür gestartet wird.</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>hg::GuidanceAdapter</name>
    <message>
        <source>Joint command refused: %1</source>
        <translation>Gelenkbefehl abgelehnt: %1</translation>
    </message>
    <message>
        <source>Moving home.</source>
        <translation>Fahre in die Grundstellung.</translation>
    </message>
</context>
<context>
    <name>hg::GuidancePanel</name>
    <message>
        <source>Link push/pull</source>
        <translation>Glied schieben/ziehen</translation>
    </message>
    <message>
        <source>End-effector drag</source>
        <translation>Endeffektor ziehen</translation>
    </message>
    <message>
        <source>Push/pull: press on a link and drag it. End-effector drag: drag the sphere at the tool, or its rings to rotate it.</source>
        <translation>Schieben/ziehen: auf ein Glied drücken und ziehen. Endeffektor ziehen: die Kugel am Werkzeug ziehen oder ihre Ringe zum Drehen.</translation>
    </message>
    <message>
        <source>Motion scaling factor K (paper Eq. 4)</source>
        <translation>Bewegungsskalierung K (Gl. 4 des Artikels)</translation>
    </message>
    <message>
        <source>Inflation of each link&apos;s convex hull into its active zone</source>
        <translation>Aufweitung der konvexen Hülle jedes Glieds zu seiner aktiven Zone</translation>
    </message>
    <message>
        <source> mm/s</source>
        <translation> mm/s</translation>
    </message>
    <message>
        <source>off</source>
        <translation>aus</translation>
    </message>
    <message>
        <source>TCP speed cap while guiding (ISO 10218 reduced speed: 250 mm/s)</source>
        <translation>TCP-Geschwindigkeitsgrenze beim Führen (reduzierte Geschwindigkeit nach ISO 10218: 250 mm/s)</translation>
    </message>
    <message>
        <source>Mode:</source>
        <translation>Modus:</translation>
    </message>
    <message>
        <source>Gain K:</source>
        <translation>Verstärkung K:</translation>
    </message>
    <message>
        <source>Zone factor:</source>
        <translation>Zonenfaktor:</translation>
    </message>
    <message>
        <source>TCP speed cap:</source>
        <translation>TCP-Geschwindigkeitsgrenze:</translation>
    </message>
    <message>
        <source>Hand filter</source>
        <translation>Handfilter</translation>
    </message>
    <message>
        <source>One Euro filter</source>
        <translation>One-Euro-Filter</translation>
    </message>
    <message>
        <source> Hz</source>
        <translation> Hz</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>A larger jump between two hand frames is ignored as a glitch</source>
        <translation>Ein größerer Sprung zwischen zwei Handposen wird als Störung verworfen</translation>
    </message>
    <message>
        <source>Min. cutoff:</source>
        <translation>Min. Grenzfrequenz:</translation>
    </message>
    <message>
        <source>Beta:</source>
        <translation>Beta:</translation>
    </message>
    <message>
        <source>Deadband:</source>
        <translation>Totband:</translation>
    </message>
    <message>
        <source>Max. jump:</source>
        <translation>Max. Sprung:</translation>
    </message>
    <message>
        <source>Last frame</source>
        <translation>Letzter Schritt</translation>
    </message>
    <message>
        <source>Nothing held.</source>
        <translation>Nichts gehalten.</translation>
    </message>
    <message>
        <source>Held %1: hand frame ignored (%2).</source>
        <translation>%1 gehalten: Handpose verworfen (%2).</translation>
    </message>
    <message>
        <source>jump too large</source>
        <translation>Sprung zu groß</translation>
    </message>
    <message>
        <source>not finite</source>
        <translation>nicht endlich</translation>
    </message>
    <message>
        <source>Holding %1.</source>
        <translation>%1 gehalten.</translation>
    </message>
    <message>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <source>Held %1 — moved: %2; clamped: %3; skipped: %4; residual %5 mm</source>
        <translation>%1 gehalten — bewegt: %2; begrenzt: %3; übersprungen: %4; Rest %5 mm</translation>
    </message>
    <message>
        <source>reached</source>
        <translation>erreicht</translation>
    </message>
    <message>
        <source>out of reach: nearest pose taken</source>
        <translation>außer Reichweite: nächste Pose angefahren</translation>
    </message>
    <message>
        <source>moving</source>
        <translation>in Bewegung</translation>
    </message>
    <message>
        <source>, near a singularity (damped)</source>
        <translation>, nahe einer Singularität (gedämpft)</translation>
    </message>
    <message>
        <source>End-effector drag: %1 (error %2 mm, %3°; %4)</source>
        <translation>Endeffektor ziehen: %1 (Fehler %2 mm, %3°; %4)</translation>
    </message>
    <message>
        <source>closed form</source>
        <translation>geschlossene Lösung</translation>
    </message>
    <message>
        <source>damped least squares</source>
        <translation>gedämpfte kleinste Quadrate</translation>
    </message>
    <message>
        <source>Live</source>
        <translation>Live</translation>
    </message>
</context>
<context>
    <name>hg::HeadsetServerAdapter</name>
    <message>
        <source>Stop the headset server before making a new token.</source>
        <translation>Den Headset-Server stoppen, bevor ein neues Token erzeugt wird.</translation>
    </message>
    <message>
        <source>Headset server: new pairing token in %1; paired headsets must pair again.</source>
        <translation>Headset-Server: neues Kopplungstoken in %1; gekoppelte Headsets müssen sich neu koppeln.</translation>
    </message>
    <message>
        <source>No robot model is loaded.</source>
        <translation>Kein Robotermodell geladen.</translation>
    </message>
    <message>
        <source>%1 is not an IP address.</source>
        <translation>%1 ist keine IP-Adresse.</translation>
    </message>
    <message>
        <source>Headset server: %1</source>
        <translation>Headset-Server: %1</translation>
    </message>
    <message>
        <source>Headset server TLS fingerprint (SHA-256): %1</source>
        <translation>TLS-Fingerabdruck des Headset-Servers (SHA-256): %1</translation>
    </message>
    <message>
        <source>Headset server stopped.</source>
        <translation>Headset-Server gestoppt.</translation>
    </message>
</context>
<context>
    <name>hg::JointBars</name>
    <message>
        <source>Last guidance frame per joint: outline = requested step, fill = applied step (green moved, red clamped at a limit, grey skipped: hand on the axis)</source>
        <translation>Letzter Führungsschritt je Gelenk: Umriss = angeforderter Schritt, Füllung = ausgeführter Schritt (grün bewegt, rot an einer Grenze begrenzt, grau übersprungen: Hand auf der Achse)</translation>
    </message>
</context>
<context>
    <name>hg::JointPlot</name>
    <message>
        <source>Joint:</source>
        <translation>Gelenk:</translation>
    </message>
    <message>
        <source>commanded</source>
        <translation>Sollwert</translation>
    </message>
    <message>
        <source>measured</source>
        <translation>Istwert</translation>
    </message>
    <message>
        <source>now</source>
        <translation>jetzt</translation>
    </message>
    <message>
        <source>t (s)</source>
        <translation>t (s)</translation>
    </message>
    <message>
        <source>angle (°)</source>
        <translation>Winkel (°)</translation>
    </message>
</context>
<context>
    <name>hg::Language</name>
    <message>
        <source>&amp;Language</source>
        <translation>&amp;Sprache</translation>
    </message>
    <message>
        <source>System Default</source>
        <translation>Systemvorgabe</translation>
    </message>
    <message>
        <source>Language</source>
        <translation>Sprache</translation>
    </message>
    <message>
        <source>The language changes at the next start of HandGuide.</source>
        <translation>Die Sprache wechselt beim nächsten Start von HandGuide.</translation>
    </message>
</context>
<context>
    <name>hg::LatencyMeter</name>
    <message>
        <source>answer latency p50 %1 µs, p99 %2 µs, max %3 µs of %4 µs; late answers %5 of %8 tolerated (%6 in the last second), controller delay %7</source>
        <translation>Antwortlatenz p50 %1 µs, p99 %2 µs, max. %3 µs von %4 µs; verspätete Antworten %5 von %8 tolerierten (%6 in der letzten Sekunde), Verzögerung laut Steuerung %7</translation>
    </message>
</context>
<context>
    <name>hg::LiveMotionView</name>
    <message>
        <source>TCP speed:</source>
        <translation>TCP-Geschwindigkeit:</translation>
    </message>
    <message>
        <source>s</source>
        <translation>s</translation>
    </message>
    <message>
        <source>% of range</source>
        <translation>% des Bereichs</translation>
    </message>
    <message>
        <source>The last 10 s of each joint&apos;s measured angle, from its lower (0 %) to its upper limit (100 %)</source>
        <translation>Die letzten 10 s des gemessenen Winkels jedes Gelenks, von seiner unteren (0 %) bis zu seiner oberen Grenze (100 %)</translation>
    </message>
    <message>
        <source>%1 mm/s of %2 mm/s</source>
        <translation>%1 mm/s von %2 mm/s</translation>
    </message>
    <message>
        <source>%1 mm/s (no cap)</source>
        <translation>%1 mm/s (keine Grenze)</translation>
    </message>
</context>
<context>
    <name>hg::MainWindow</name>
    <message>
        <source>No robot</source>
        <translation>Kein Roboter</translation>
    </message>
    <message>
        <source>%1: disconnected</source>
        <translation>%1: getrennt</translation>
    </message>
    <message>
        <source>%1: waiting</source>
        <translation>%1: wartet</translation>
    </message>
    <message>
        <source>%1: moving</source>
        <translation>%1: in Bewegung</translation>
    </message>
    <message>
        <source>%1: at rest</source>
        <translation>%1: in Ruhe</translation>
    </message>
    <message>
        <source>%1: LOST</source>
        <translation>%1: VERBINDUNG VERLOREN</translation>
    </message>
    <message>
        <source>%1: FAULT</source>
        <translation>%1: FEHLER</translation>
    </message>
    <message>
        <source>HandGuide</source>
        <translation>HandGuide</translation>
    </message>
    <message>
        <source>The 3D view needs OpenGL widgets, which the &apos;%1&apos; platform does not provide.</source>
        <translation>Die 3D-Ansicht benötigt OpenGL-Widgets, die die Plattform &apos;%1&apos; nicht bietet.</translation>
    </message>
    <message>
        <source>HandGuide — %1</source>
        <translation>HandGuide — %1</translation>
    </message>
    <message>
        <source>%1 fps</source>
        <translation>%1 fps</translation>
    </message>
    <message>
        <source>3D view unavailable: %1</source>
        <translation>3D-Ansicht nicht verfügbar: %1</translation>
    </message>
    <message>
        <source>Robot</source>
        <translation>Roboter</translation>
    </message>
    <message>
        <source>Guidance</source>
        <translation>Führung</translation>
    </message>
    <message>
        <source>Registration</source>
        <translation>Registrierung</translation>
    </message>
    <message>
        <source>Trajectories</source>
        <translation>Bahnen</translation>
    </message>
    <message>
        <source>Connections</source>
        <translation>Verbindungen</translation>
    </message>
    <message>
        <source>Log</source>
        <translation>Protokoll</translation>
    </message>
    <message>
        <source>&amp;Stop All Motion</source>
        <translation>Alle Bewegungen &amp;stoppen</translation>
    </message>
    <message>
        <source>Stop all motion now (Esc)</source>
        <translation>Alle Bewegungen sofort stoppen (Esc)</translation>
    </message>
    <message>
        <source>Open &amp;Model…</source>
        <translation>&amp;Modell öffnen…</translation>
    </message>
    <message>
        <source>Open Robot Model</source>
        <translation>Robotermodell öffnen</translation>
    </message>
    <message>
        <source>Robot descriptions (*.urdf *.xacro);;All files (*)</source>
        <translation>Roboterbeschreibungen (*.urdf *.xacro);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Open S&amp;can…</source>
        <translation>S&amp;can öffnen…</translation>
    </message>
    <message>
        <source>Ctrl+Shift+O</source>
        <translation>Ctrl+Shift+O</translation>
    </message>
    <message>
        <source>Open Spatial Scan</source>
        <translation>Raumscan öffnen</translation>
    </message>
    <message>
        <source>Scans (*.ply *.pcd *.obj *.stl);;All files (*)</source>
        <translation>Scans (*.ply *.pcd *.obj *.stl);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Save Screens&amp;hot…</source>
        <translation>Bildschirmfoto &amp;speichern…</translation>
    </message>
    <message>
        <source>Save Screenshot</source>
        <translation>Bildschirmfoto speichern</translation>
    </message>
    <message>
        <source>PNG images (*.png)</source>
        <translation>PNG-Bilder (*.png)</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>&amp;Home</source>
        <translation>&amp;Grundstellung</translation>
    </message>
    <message>
        <source>Ctrl+H</source>
        <translation>Ctrl+H</translation>
    </message>
    <message>
        <source>Connect &amp;Simulated Robot</source>
        <translation>&amp;Simulierten Roboter verbinden</translation>
    </message>
    <message>
        <source>&amp;Disconnect Robot</source>
        <translation>Roboter &amp;trennen</translation>
    </message>
    <message>
        <source>&amp;Fit View</source>
        <translation>&amp;Ansicht einpassen</translation>
    </message>
    <message>
        <source>F</source>
        <translation>F</translation>
    </message>
    <message>
        <source>F&amp;ront View</source>
        <translation>&amp;Vorderansicht</translation>
    </message>
    <message>
        <source>1</source>
        <translation>1</translation>
    </message>
    <message>
        <source>&amp;Side View</source>
        <translation>&amp;Seitenansicht</translation>
    </message>
    <message>
        <source>3</source>
        <translation>3</translation>
    </message>
    <message>
        <source>&amp;Top View</source>
        <translation>&amp;Draufsicht</translation>
    </message>
    <message>
        <source>7</source>
        <translation>7</translation>
    </message>
    <message>
        <source>Active &amp;Zones</source>
        <translation>Aktive &amp;Zonen</translation>
    </message>
    <message>
        <source>Z</source>
        <translation>Z</translation>
    </message>
    <message>
        <source>S&amp;can</source>
        <translation>S&amp;can</translation>
    </message>
    <message>
        <source>S</source>
        <translation>S</translation>
    </message>
    <message>
        <source>&amp;Grid</source>
        <translation>&amp;Raster</translation>
    </message>
    <message>
        <source>G</source>
        <translation>G</translation>
    </message>
    <message>
        <source>Seed &amp;Cube</source>
        <translation>Start&amp;würfel</translation>
    </message>
    <message>
        <source>Hand &amp;Tracer</source>
        <translation>Hand&amp;spur</translation>
    </message>
    <message>
        <source>Link &amp;Push/Pull</source>
        <translation>Glied &amp;schieben/ziehen</translation>
    </message>
    <message>
        <source>Ctrl+1</source>
        <translation>Ctrl+1</translation>
    </message>
    <message>
        <source>&amp;End-Effector Drag</source>
        <translation>&amp;Endeffektor ziehen</translation>
    </message>
    <message>
        <source>Ctrl+2</source>
        <translation>Ctrl+2</translation>
    </message>
    <message>
        <source>&amp;About HandGuide</source>
        <translation>&amp;Über HandGuide</translation>
    </message>
    <message>
        <source>About HandGuide</source>
        <translation>Über HandGuide</translation>
    </message>
    <message>
        <source>&lt;b&gt;HandGuide&lt;/b&gt; %1&lt;br&gt;Sensorless hand guidance of industrial robots.&lt;br&gt;3D view: %2</source>
        <translation>&lt;b&gt;HandGuide&lt;/b&gt; %1&lt;br&gt;Sensorlose Handführung von Industrierobotern.&lt;br&gt;3D-Ansicht: %2</translation>
    </message>
    <message>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>Recent Models</source>
        <translation>Zuletzt geöffnete Modelle</translation>
    </message>
    <message>
        <source>Recent Scans</source>
        <translation>Zuletzt geöffnete Scans</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <source>Panels</source>
        <translation>Fenster</translation>
    </message>
    <message>
        <source>&amp;Robot</source>
        <translation>&amp;Roboter</translation>
    </message>
    <message>
        <source>&amp;Guidance</source>
        <translation>&amp;Führung</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>&amp;Hilfe</translation>
    </message>
    <message>
        <source>Safety</source>
        <translation>Sicherheit</translation>
    </message>
    <message>
        <source>Main</source>
        <translation>Haupt</translation>
    </message>
    <message>
        <source>Cannot load the scan: %1</source>
        <translation>Der Scan kann nicht geladen werden: %1</translation>
    </message>
    <message>
        <source>Mode: end-effector drag</source>
        <translation>Modus: Endeffektor ziehen</translation>
    </message>
    <message>
        <source>Mode: link push/pull</source>
        <translation>Modus: Glied schieben/ziehen</translation>
    </message>
    <message>
        <source>Scan: %1 (%2 points)</source>
        <translation>Scan: %1 (%2 Punkte)</translation>
    </message>
    <message>
        <source>No scan loaded</source>
        <translation>Kein Scan geladen</translation>
    </message>
    <message>
        <source>Save &amp;Cell…</source>
        <translation>&amp;Zelle speichern…</translation>
    </message>
    <message>
        <source>Ctrl+Alt+S</source>
        <translation>Ctrl+Alt+S</translation>
    </message>
    <message>
        <source>Save Cell</source>
        <translation>Zelle speichern</translation>
    </message>
    <message>
        <source>HandGuide cells (*.hgcell)</source>
        <translation>HandGuide-Zellen (*.hgcell)</translation>
    </message>
    <message>
        <source>Open C&amp;ell…</source>
        <translation>Z&amp;elle öffnen…</translation>
    </message>
    <message>
        <source>Open Cell</source>
        <translation>Zelle öffnen</translation>
    </message>
    <message>
        <source>HandGuide cells (*.hgcell);;All files (*)</source>
        <translation>HandGuide-Zellen (*.hgcell);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Cannot save the cell: %1</source>
        <translation>Die Zelle kann nicht gespeichert werden: %1</translation>
    </message>
    <message>
        <source>Saved the cell %1.</source>
        <translation>Zelle %1 gespeichert.</translation>
    </message>
    <message>
        <source>Cannot open the cell: %1</source>
        <translation>Die Zelle kann nicht geöffnet werden: %1</translation>
    </message>
    <message>
        <source>Cannot open the cell %1: %2</source>
        <translation>Die Zelle %1 kann nicht geöffnet werden: %2</translation>
    </message>
    <message>
        <source>Opened the cell %1.</source>
        <translation>Zelle %1 geöffnet.</translation>
    </message>
    <message>
        <source>&amp;New Trajectory</source>
        <translation>&amp;Neue Bahn</translation>
    </message>
    <message>
        <source>Open &amp;Trajectory…</source>
        <translation>B&amp;ahn öffnen…</translation>
    </message>
    <message>
        <source>Open Trajectory</source>
        <translation>Bahn öffnen</translation>
    </message>
    <message>
        <source>Trajectories (*.json *.journal *.csv);;All files (*)</source>
        <translation>Bahnen (*.json *.journal *.csv);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>&amp;Save Trajectory</source>
        <translation>Bahn s&amp;peichern</translation>
    </message>
    <message>
        <source>Save Trajectory &amp;As…</source>
        <translation>Bahn speichern &amp;unter…</translation>
    </message>
    <message>
        <source>Save Trajectory As</source>
        <translation>Bahn speichern unter</translation>
    </message>
    <message>
        <source>Trajectories (*.json)</source>
        <translation>Bahnen (*.json)</translation>
    </message>
    <message>
        <source>&amp;Collision Checking</source>
        <translation>&amp;Kollisionsprüfung</translation>
    </message>
    <message>
        <source>Slow down near the scan and near the robot&apos;s own links, and stop short of them (the scan once the robot is placed in it)</source>
        <translation>Nahe am Scan und an den eigenen Gliedern des Roboters langsamer werden und vor ihnen anhalten (den Scan, sobald der Roboter darin platziert ist)</translation>
    </message>
    <message>
        <source>Ctrl+Shift+M</source>
        <translation>Ctrl+Shift+M</translation>
    </message>
    <message>
        <source>Ctrl+Shift+T</source>
        <translation>Ctrl+Shift+T</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>&amp;Rückgängig</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>&amp;Wiederherstellen</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Bearbeiten</translation>
    </message>
    <message>
        <source>The TCP speed cap starts at %1 mm/s: a raised cap or no cap lasts for the session it was set in only.</source>
        <translation>Die TCP-Geschwindigkeitsgrenze beginnt bei %1 mm/s: Eine angehobene oder abgeschaltete Grenze gilt nur für die Sitzung, in der sie gesetzt wurde.</translation>
    </message>
</context>
<context>
    <name>hg::RegistrationJob</name>
    <message>
        <source>a registration is running already</source>
        <translation>eine Registrierung läuft bereits</translation>
    </message>
    <message>
        <source>registration needs a robot model and a scan</source>
        <translation>die Registrierung braucht ein Robotermodell und einen Scan</translation>
    </message>
</context>
<context>
    <name>hg::RegistrationPanel</name>
    <message>
        <source>X:</source>
        <translation>X:</translation>
    </message>
    <message>
        <source>Y:</source>
        <translation>Y:</translation>
    </message>
    <message>
        <source>Z:</source>
        <translation>Z:</translation>
    </message>
    <message>
        <source>Yaw:</source>
        <translation>Gierwinkel:</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>°</source>
        <translation>°</translation>
    </message>
    <message>
        <source>Seed pose (world frame)</source>
        <translation>Startpose (Weltkoordinaten)</translation>
    </message>
    <message>
        <source>Place the seed cube on the robot base in the scan: it is the initial guess for registration. Drag its arrows or ring in the 3D view.</source>
        <translation>Den Startwürfel im Scan auf den Roboterfuß setzen: er ist die Anfangsschätzung der Registrierung. Seine Pfeile oder seinen Ring in der 3D-Ansicht ziehen.</translation>
    </message>
    <message>
        <source>Display scale of the robot hologram for teleoperation; hand motion is scaled back into the robot&apos;s own size</source>
        <translation>Anzeigemaßstab des Roboterhologramms für die Teleoperation; Handbewegungen werden auf die Größe des Roboters zurückskaliert</translation>
    </message>
    <message>
        <source>Display scale:</source>
        <translation>Anzeigemaßstab:</translation>
    </message>
    <message>
        <source>Place Robot at Seed</source>
        <translation>Roboter am Startwürfel platzieren</translation>
    </message>
    <message>
        <source>vertices</source>
        <translation>Eckpunkte</translation>
    </message>
    <message>
        <source>points</source>
        <translation>Punkte</translation>
    </message>
    <message>
        <source>Registration</source>
        <translation>Registrierung</translation>
    </message>
    <message>
        <source>Register Robot to Scan</source>
        <translation>Roboter am Scan registrieren</translation>
    </message>
    <message>
        <source>Align the robot model, at its current joints, to the scan, starting from the seed pose</source>
        <translation>Das Robotermodell in seiner aktuellen Gelenkstellung am Scan ausrichten, ausgehend von der Startpose</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Cannot register: %1</source>
        <translation>Registrierung nicht möglich: %1</translation>
    </message>
    <message>
        <source>Registering the robot to the scan…</source>
        <translation>Registriere den Roboter am Scan…</translation>
    </message>
    <message>
        <source>Registering…</source>
        <translation>Registriere…</translation>
    </message>
    <message>
        <source>Registration cancelled.</source>
        <translation>Registrierung abgebrochen.</translation>
    </message>
    <message>
        <source>Registration failed: %1</source>
        <translation>Registrierung fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>RMS %1 mm, fitness %2, overlap %3, %4 ms — %5</source>
        <translation>RMS %1 mm, Fitness %2, Überdeckung %3, %4 ms — %5</translation>
    </message>
    <message>
        <source>Registration: %1</source>
        <translation>Registrierung: %1</translation>
    </message>
    <message>
        <source>No scan loaded: open one to register the robot to it.</source>
        <translation>Kein Scan geladen: einen öffnen, um den Roboter daran zu registrieren.</translation>
    </message>
    <message>
        <source>Scan (world frame)</source>
        <translation>Scan (Weltkoordinaten)</translation>
    </message>
    <message>
        <source>Open Scan…</source>
        <translation>Scan öffnen…</translation>
    </message>
    <message>
        <source>Load a spatial scan: PLY, OBJ, STL or PCD</source>
        <translation>Einen Raumscan laden: PLY, OBJ, STL oder PCD</translation>
    </message>
    <message>
        <source>Use Headset Mesh</source>
        <translation>Headset-Mesh verwenden</translation>
    </message>
    <message>
        <source>Take the spatial mesh the connected headset uploaded</source>
        <translation>Das Raum-Mesh verwenden, das das verbundene Headset hochgeladen hat</translation>
    </message>
    <message>
        <source>Accept</source>
        <translation>Übernehmen</translation>
    </message>
    <message>
        <source>Use this pose: headset input may then move the real robot</source>
        <translation>Diese Pose verwenden: Headset-Eingaben können danach den realen Roboter bewegen</translation>
    </message>
    <message>
        <source>Reject</source>
        <translation>Verwerfen</translation>
    </message>
    <message>
        <source>Discard this pose and go back to the placement before the run</source>
        <translation>Diese Pose verwerfen und zur Platzierung vor dem Lauf zurückkehren</translation>
    </message>
    <message>
        <source>Manual placement (teleoperation mode)</source>
        <translation>Manuelle Platzierung (Teleoperationsmodus)</translation>
    </message>
    <message>
        <source>Typing a placement here is the operator&apos;s explicit choice of teleoperation mode: it references the robot without a registration</source>
        <translation>Eine hier eingegebene Platzierung ist die ausdrückliche Wahl des Teleoperationsmodus durch den Bediener: Damit wird der Roboter ohne Registrierung referenziert</translation>
    </message>
    <message>
        <source>Open Spatial Scan</source>
        <translation>Raumscan öffnen</translation>
    </message>
    <message>
        <source>Scans (*.ply *.pcd *.obj *.stl);;All files (*)</source>
        <translation>Scans (*.ply *.pcd *.obj *.stl);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>No headset has uploaded a mesh yet.</source>
        <translation>Noch kein Headset hat ein Mesh hochgeladen.</translation>
    </message>
    <message>
        <source>headset mesh</source>
        <translation>Headset-Mesh</translation>
    </message>
    <message>
        <source>No robot model loaded.</source>
        <translation>Kein Robotermodell geladen.</translation>
    </message>
    <message>
        <source>The robot is not referenced to the scan.</source>
        <translation>Der Roboter ist nicht auf den Scan referenziert.</translation>
    </message>
    <message>
        <source>Registration accepted (%1).</source>
        <translation>Registrierung übernommen (%1).</translation>
    </message>
    <message>
        <source>Placed by hand (teleoperation mode).</source>
        <translation>Von Hand platziert (Teleoperationsmodus).</translation>
    </message>
    <message>
        <source>%1 Headset input may move the robot.</source>
        <translation>%1 Headset-Eingaben dürfen den Roboter bewegen.</translation>
    </message>
    <message>
        <source>%1 Headset input is blocked: %2</source>
        <translation>%1 Headset-Eingaben sind gesperrt: %2</translation>
    </message>
    <message>
        <source>%1 — %2 %3</source>
        <translation>%1 — %2 %3</translation>
    </message>
    <message>
        <source>passes the gate: Accept or Reject it</source>
        <translation>besteht die Qualitätsprüfung: „Übernehmen“ oder „Verwerfen“ wählen</translation>
    </message>
    <message>
        <source>fails the gate: %1</source>
        <translation>besteht die Qualitätsprüfung nicht: %1</translation>
    </message>
    <message>
        <source>RMS %1 mm, fitness %2</source>
        <translation>RMS %1 mm, Fitness %2</translation>
    </message>
    <message>
        <source>Accepted: %1</source>
        <translation>Übernommen: %1</translation>
    </message>
    <message>
        <source>Registration accepted: %1</source>
        <translation>Registrierung übernommen: %1</translation>
    </message>
    <message>
        <source>Rejected: %1</source>
        <translation>Verworfen: %1</translation>
    </message>
    <message>
        <source>Registration rejected.</source>
        <translation>Registrierung verworfen.</translation>
    </message>
    <message>
        <source>Advanced</source>
        <translation>Erweitert</translation>
    </message>
    <message>
        <source>The registration method and the quality gate&apos;s thresholds</source>
        <translation>Das Registrierverfahren und die Schwellen der Qualitätsprüfung</translation>
    </message>
    <message>
        <source>passes the gate</source>
        <translation>besteht die Qualitätsprüfung</translation>
    </message>
    <message>
        <source>Registration restored from the cell file (%1), not verified in this session.</source>
        <translation>Registrierung aus der Zellendatei wiederhergestellt (%1), in dieser Sitzung nicht bestätigt.</translation>
    </message>
    <message>
        <source>The headset&apos;s world frame was reset: the registration is stale.</source>
        <translation>Das Weltkoordinatensystem des Headsets wurde zurückgesetzt: Die Registrierung ist veraltet.</translation>
    </message>
    <message>
        <source>From the cell file: %1</source>
        <translation>Aus der Zellendatei: %1</translation>
    </message>
    <message>
        <source>Last drift check: the spatial map moved %1 mm / %2° under the robot, within the bound.</source>
        <translation>Letzte Driftprüfung: Die Raumkarte hat sich um %1 mm / %2° unter dem Roboter verschoben, innerhalb der Grenze.</translation>
    </message>
    <message>
        <source>The spatial map moved %1 mm / %2° under the robot: the registration is stale.</source>
        <translation>Die Raumkarte hat sich um %1 mm / %2° unter dem Roboter verschoben: Die Registrierung ist veraltet.</translation>
    </message>
    <message>
        <source>%1; %2</source>
        <translation>%1; %2</translation>
    </message>
</context>
<context>
    <name>hg::RegistrationResults</name>
    <message>
        <source>RMS:</source>
        <translation>RMS:</translation>
    </message>
    <message>
        <source>Fitness:</source>
        <translation>Fitness:</translation>
    </message>
    <message>
        <source>Overlap:</source>
        <translation>Überdeckung:</translation>
    </message>
    <message>
        <source>Explained:</source>
        <translation>Erklärter Anteil:</translation>
    </message>
    <message>
        <source>Ambiguity:</source>
        <translation>Mehrdeutigkeit:</translation>
    </message>
    <message>
        <source>Time:</source>
        <translation>Zeit:</translation>
    </message>
    <message>
        <source>Quality gate:</source>
        <translation>Qualitätsprüfung:</translation>
    </message>
    <message>
        <source>Residual RMS per ICP iteration (final alignment)</source>
        <translation>RMS des Restfehlers je ICP-Iteration (abschließende Ausrichtung)</translation>
    </message>
    <message>
        <source>iteration</source>
        <translation>Iteration</translation>
    </message>
    <message>
        <source>The paper&apos;s pipeline (PCL&apos;s ICP) reports no residual per iteration.</source>
        <translation>Die Pipeline des Artikels (ICP von PCL) liefert keinen Restfehler je Iteration.</translation>
    </message>
    <message>
        <source>—</source>
        <translation>—</translation>
    </message>
    <message>
        <source>%1 mm</source>
        <translation>%1 mm</translation>
    </message>
    <message>
        <source>not measured by this method</source>
        <translation>von dieser Methode nicht gemessen</translation>
    </message>
    <message>
        <source>%1 ms, %2 hypotheses, %3 iterations</source>
        <translation>%1 ms, %2 Hypothesen, %3 Iterationen</translation>
    </message>
    <message>
        <source>passed</source>
        <translation>bestanden</translation>
    </message>
    <message>
        <source>failed: %1</source>
        <translation>nicht bestanden: %1</translation>
    </message>
    <message>
        <source>fitness %1 is below %2: the model does not match the scan</source>
        <translation>Fitness %1 liegt unter %2: Das Modell passt nicht zum Scan</translation>
    </message>
    <message>
        <source>RMS %1 mm exceeds %2 mm</source>
        <translation>RMS %1 mm überschreitet %2 mm</translation>
    </message>
    <message>
        <source>only %1% of the scan near the robot lies on it (need %2%): misaligned</source>
        <translation>nur %1 % des Scans nahe am Roboter liegen auf ihm (nötig: %2 %): falsch ausgerichtet</translation>
    </message>
    <message>
        <source>ambiguous: another pose fits %1% as well (limit %2%)</source>
        <translation>mehrdeutig: Eine andere Pose passt zu %1 % ebenso gut (Grenze %2 %)</translation>
    </message>
    <message>
        <source>point-to-plane residual (mm)</source>
        <translation>Punkt-zu-Ebene-Restfehler (mm)</translation>
    </message>
    <message>
        <source>The %1 iterations of the final alignment, as its point-to-plane residual. The RMS above is the closest-point distance over the inliers; its iteration count includes the search&apos;s refinements.</source>
        <translation>Die %1 Iterationen der abschließenden Ausrichtung, als deren Punkt-zu-Ebene-Restfehler. Der RMS oben ist der Abstand zum nächsten Punkt über die Inlier; seine Iterationszahl enthält die Verfeinerungen der Suche.</translation>
    </message>
    <message>
        <source>95 % bound:</source>
        <translation>95-%-Schranke:</translation>
    </message>
    <message>
        <source>%1 mm, %2° (the collision stop against the scan adds it)</source>
        <translation>%1 mm, %2° (der Kollisionsstopp vor dem Scan rechnet sie hinzu)</translation>
    </message>
    <message>
        <source>none from this method</source>
        <translation>keine bei diesem Verfahren</translation>
    </message>
    <message>
        <source>the scan shows the robot&apos;s left side only: scan it from its right</source>
        <translation>der Scan zeigt nur die linke Seite des Roboters: scannen Sie ihn auch von rechts</translation>
    </message>
    <message>
        <source>the scan shows the robot&apos;s right side only: scan it from its left</source>
        <translation>der Scan zeigt nur die rechte Seite des Roboters: scannen Sie ihn auch von links</translation>
    </message>
    <message>
        <source>the scan shows the robot&apos;s front only: scan it from its back</source>
        <translation>der Scan zeigt nur die Vorderseite des Roboters: scannen Sie ihn auch von hinten</translation>
    </message>
    <message>
        <source>the scan shows the robot&apos;s back only: scan it from its front</source>
        <translation>der Scan zeigt nur die Rückseite des Roboters: scannen Sie ihn auch von vorn</translation>
    </message>
    <message>
        <source>Second view:</source>
        <translation>Zweite Ansicht:</translation>
    </message>
    <message>
        <source>not needed</source>
        <translation>nicht nötig</translation>
    </message>
</context>
<context>
    <name>hg::RegistrationSettingsForm</name>
    <message>
        <source>Parameters</source>
        <translation>Parameter</translation>
    </message>
    <message>
        <source>Ours (search, point-to-plane ICP)</source>
        <translation>Eigene (Suche, Punkt-zu-Ebene-ICP)</translation>
    </message>
    <message>
        <source>Paper (PCL MLS + ICP)</source>
        <translation>Artikel (PCL MLS + ICP)</translation>
    </message>
    <message>
        <source>Ours searches around the seed and survives a rough seed; the paper&apos;s pipeline runs PCL&apos;s ICP from the seed as it is</source>
        <translation>Die eigene Methode sucht um die Startpose herum und verkraftet eine grobe Startpose; die Pipeline des Artikels führt den ICP von PCL unverändert ab der Startpose aus</translation>
    </message>
    <message>
        <source>Method:</source>
        <translation>Methode:</translation>
    </message>
    <message>
        <source>Points drawn from a mesh scan (point clouds are used as they are)</source>
        <translation>Aus einem Mesh-Scan entnommene Punkte (Punktwolken werden unverändert verwendet)</translation>
    </message>
    <message>
        <source>Samples:</source>
        <translation>Abtastpunkte:</translation>
    </message>
    <message>
        <source> m</source>
        <translation> m</translation>
    </message>
    <message>
        <source>automatic</source>
        <translation>automatisch</translation>
    </message>
    <message>
        <source>The scan is cropped to this radius around the seed</source>
        <translation>Der Scan wird auf diesen Radius um die Startpose zugeschnitten</translation>
    </message>
    <message>
        <source>Crop radius:</source>
        <translation>Zuschnittradius:</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>method default</source>
        <translation>Methodenvorgabe</translation>
    </message>
    <message>
        <source>Moving-least-squares smoothing radius; 0 mm: no smoothing</source>
        <translation>Radius der Moving-Least-Squares-Glättung; 0 mm: keine Glättung</translation>
    </message>
    <message>
        <source>MLS radius:</source>
        <translation>MLS-Radius:</translation>
    </message>
    <message>
        <source>Least share of the visible model points with a scan point near</source>
        <translation>Mindestanteil der sichtbaren Modellpunkte mit einem nahen Scanpunkt</translation>
    </message>
    <message>
        <source>Gate: min. fitness:</source>
        <translation>Prüfung: min. Fitness:</translation>
    </message>
    <message>
        <source>Gate: max. RMS:</source>
        <translation>Prüfung: max. RMS:</translation>
    </message>
    <message>
        <source>Largest support of the runner-up pose over the best one (ours only)</source>
        <translation>Größte Unterstützung der zweitbesten Pose im Verhältnis zur besten (nur eigene Methode)</translation>
    </message>
    <message>
        <source>Gate: max. ambiguity:</source>
        <translation>Prüfung: max. Mehrdeutigkeit:</translation>
    </message>
    <message>
        <source>Least share of the scan near the posed robot that lies on its surface</source>
        <translation>Mindestanteil des Scans nahe dem platzierten Roboter, der auf dessen Oberfläche liegt</translation>
    </message>
    <message>
        <source>Gate: min. explained:</source>
        <translation>Prüfung: min. erklärter Anteil:</translation>
    </message>
</context>
<context>
    <name>hg::ReplayController</name>
    <message>
        <source>Replay needs a connected robot.</source>
        <translation>Zum Abspielen muss ein Roboter verbunden sein.</translation>
    </message>
    <message>
        <source>Idle</source>
        <translation>Bereit</translation>
    </message>
    <message>
        <source>Moving slowly to the first waypoint…</source>
        <translation>Fahre langsam zum ersten Wegpunkt…</translation>
    </message>
    <message>
        <source>At the first waypoint: confirm to play.</source>
        <translation>Am ersten Wegpunkt: zum Abspielen bestätigen.</translation>
    </message>
    <message>
        <source>Playing</source>
        <translation>Wird abgespielt</translation>
    </message>
    <message>
        <source>Paused</source>
        <translation>Angehalten</translation>
    </message>
    <message>
        <source>Stepping</source>
        <translation>Schrittbetrieb</translation>
    </message>
    <message>
        <source>Finished at the last waypoint</source>
        <translation>Am letzten Wegpunkt beendet</translation>
    </message>
    <message>
        <source>Fault: %1</source>
        <translation>Fehler: %1</translation>
    </message>
    <message>
        <source>Replay waits: %1.</source>
        <translation>Die Wiedergabe wartet: %1.</translation>
    </message>
</context>
<context>
    <name>hg::RobotLinkAdapter</name>
    <message>
        <source>disconnected</source>
        <translation>getrennt</translation>
    </message>
    <message>
        <source>waiting for the robot</source>
        <translation>wartet auf den Roboter</translation>
    </message>
    <message>
        <source>connected</source>
        <translation>verbunden</translation>
    </message>
    <message>
        <source>connection lost</source>
        <translation>Verbindung verloren</translation>
    </message>
    <message>
        <source>fault</source>
        <translation>Fehler</translation>
    </message>
    <message>
        <source>Simulated robot</source>
        <translation>Simulierter Roboter</translation>
    </message>
    <message>
        <source>KUKA RSI</source>
        <translation>KUKA RSI</translation>
    </message>
    <message>
        <source>No robot model is loaded.</source>
        <translation>Kein Robotermodell geladen.</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>Connected the simulated robot.</source>
        <translation>Simulierter Roboter verbunden.</translation>
    </message>
    <message>
        <source>Serving KUKA RSI on %1:%2.</source>
        <translation>KUKA RSI auf %1:%2 bereitgestellt.</translation>
    </message>
    <message>
        <source>Disconnected the robot.</source>
        <translation>Roboter getrennt.</translation>
    </message>
    <message>
        <source>No robot</source>
        <translation>Kein Roboter</translation>
    </message>
    <message>
        <source>KUKA RSI %1:%2</source>
        <translation>KUKA RSI %1:%2</translation>
    </message>
    <message>
        <source>Robot link: %1%2</source>
        <translation>Roboterverbindung: %1%2</translation>
    </message>
</context>
<context>
    <name>hg::RobotPanel</name>
    <message>
        <source>Model</source>
        <translation>Modell</translation>
    </message>
    <message>
        <source>Load Model…</source>
        <translation>Modell laden…</translation>
    </message>
    <message>
        <source>Open a URDF or xacro robot description</source>
        <translation>Eine URDF- oder xacro-Roboterbeschreibung öffnen</translation>
    </message>
    <message>
        <source>folders separated by &apos;:&apos;</source>
        <translation>Ordner, durch &apos;:&apos; getrennt</translation>
    </message>
    <message>
        <source>Where package:// URIs and $(find) look, before ROS_PACKAGE_PATH and the model&apos;s own package</source>
        <translation>Wo package://-URIs und $(find) suchen, vor ROS_PACKAGE_PATH und dem eigenen Paket des Modells</translation>
    </message>
    <message>
        <source>Package paths:</source>
        <translation>Paketpfade:</translation>
    </message>
    <message>
        <source>Joints (commanded / measured)</source>
        <translation>Gelenke (Sollwert / Istwert)</translation>
    </message>
    <message>
        <source>Home</source>
        <translation>Grundstellung</translation>
    </message>
    <message>
        <source>Tool pose in the robot base frame: X Y Z in mm, A B C in degrees (KUKA Z-Y-X Euler angles)</source>
        <translation>Werkzeugpose im Roboterfußkoordinatensystem: X Y Z in mm, A B C in Grad (KUKA-Z-Y-X-Eulerwinkel)</translation>
    </message>
    <message>
        <source>Open Robot Model</source>
        <translation>Robotermodell öffnen</translation>
    </message>
    <message>
        <source>Robot descriptions (*.urdf *.xacro *.urdf.xacro);;All files (*)</source>
        <translation>Roboterbeschreibungen (*.urdf *.xacro *.urdf.xacro);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>No robot model loaded.</source>
        <translation>Kein Robotermodell geladen.</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; — %2 joints&lt;br&gt;&lt;small&gt;%3&lt;/small&gt;</source>
        <translation>&lt;b&gt;%1&lt;/b&gt; — %2 Gelenke&lt;br&gt;&lt;small&gt;%3&lt;/small&gt;</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>°</source>
        <translation>°</translation>
    </message>
    <message>
        <source>Measured by the robot link</source>
        <translation>Vom Roboter gemessen</translation>
    </message>
    <message>
        <source>Tool (%1): X %2  Y %3  Z %4 mm
A %5  B %6  C %7°</source>
        <translation>Werkzeug (%1): X %2  Y %3  Z %4 mm
A %5  B %6  C %7°</translation>
    </message>
    <message>
        <source>Move to the robot&apos;s home pose (the group state &quot;home&quot; of its SRDF; without one, every joint at zero)</source>
        <translation>In die Grundstellung des Roboters fahren (der Gruppenzustand „home“ seines SRDF; ohne ihn alle Gelenke auf null)</translation>
    </message>
</context>
<context>
    <name>hg::RsiDoctorBox</name>
    <message>
        <source> s</source>
        <translation> s</translation>
    </message>
    <message>
        <source>How long to listen for the controller: start the KRL program on it meanwhile</source>
        <translation>Wie lange auf die Steuerung gewartet wird: währenddessen das KRL-Programm auf ihr starten</translation>
    </message>
    <message>
        <source>optional</source>
        <translation>optional</translation>
    </message>
    <message>
        <source>The controller&apos;s ETHERNET configuration file (Controller Files writes it): its IP_NUMBER, PORT, SENTYPE and elements are checked too</source>
        <translation>Die ETHERNET-Konfigurationsdatei der Steuerung (Steuerungsdateien schreibt sie): Auch ihre IP_NUMBER, ihr PORT, ihr SENTYPE und ihre Elemente werden geprüft</translation>
    </message>
    <message>
        <source>Choose…</source>
        <translation>Auswählen…</translation>
    </message>
    <message>
        <source>Listen for:</source>
        <translation>Lauschen für:</translation>
    </message>
    <message>
        <source>ETHERNET file:</source>
        <translation>ETHERNET-Datei:</translation>
    </message>
    <message>
        <source>Test Connection</source>
        <translation>Verbindung testen</translation>
    </message>
    <message>
        <source>Listen on the RSI address and port, answer the controller with zero corrections (the robot holds its pose) and say what is wrong with the connection</source>
        <translation>Auf RSI-Adresse und -Port lauschen, der Steuerung mit Nullkorrekturen antworten (der Roboter hält seine Pose) und sagen, was an der Verbindung nicht stimmt</translation>
    </message>
    <message>
        <source>The Controller&apos;s ETHERNET Configuration</source>
        <translation>Die ETHERNET-Konfiguration der Steuerung</translation>
    </message>
    <message>
        <source>ETHERNET configuration (*.xml);;All files (*)</source>
        <translation>ETHERNET-Konfiguration (*.xml);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Test cancelled after %1 s: nothing judged.</source>
        <translation>Test nach %1 s abgebrochen: nichts beurteilt.</translation>
    </message>
    <message>
        <source>Open a robot model first: the doctor checks the axes against its limits.</source>
        <translation>Zuerst ein Robotermodell öffnen: Der Test prüft die Achsen gegen seine Grenzen.</translation>
    </message>
    <message>
        <source>The RSI server serves on port %1 now: disconnect it first, the test would have to listen on the same port.</source>
        <translation>Der RSI-Server ist gerade auf Port %1 aktiv: zuerst trennen, der Test müsste auf demselben Port lauschen.</translation>
    </message>
    <message>
        <source>Listening on %1:%2 for %3 s: start the KRL program on the controller now.</source>
        <translation>Lausche %3 s auf %1:%2: jetzt das KRL-Programm auf der Steuerung starten.</translation>
    </message>
    <message>
        <source>Cannot listen on %1: %2</source>
        <translation>Lauschen auf %1 nicht möglich: %2</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
</context>
<context>
    <name>hg::ScanAdapter</name>
    <message>
        <source>Cannot load the scan: %1</source>
        <translation>Der Scan kann nicht geladen werden: %1</translation>
    </message>
    <message>
        <source>Loaded scan %1: %2 %3</source>
        <translation>Scan %1 geladen: %2 %3</translation>
    </message>
    <message>
        <source>vertices</source>
        <translation>Eckpunkte</translation>
    </message>
    <message>
        <source>points</source>
        <translation>Punkte</translation>
    </message>
    <message>
        <source>Took the scan %1: %2 vertices, %3 triangles</source>
        <translation>Scan %1 übernommen: %2 Eckpunkte, %3 Dreiecke</translation>
    </message>
</context>
<context>
    <name>hg::SessionController</name>
    <message>
        <source>Cannot load %1: %2</source>
        <translation>%1 kann nicht geladen werden: %2</translation>
    </message>
    <message>
        <source>Loaded %1 (%2 joints) from %3</source>
        <translation>%1 (%2 Gelenke) aus %3 geladen</translation>
    </message>
    <message>
        <source>Stop: all motion halted.</source>
        <translation>Stopp: alle Bewegungen angehalten.</translation>
    </message>
    <message>
        <source>error: </source>
        <translation>Fehler: </translation>
    </message>
    <message>
        <source>warning: </source>
        <translation>Warnung: </translation>
    </message>
    <message>
        <source>Cell: the scan cannot be opened: %1</source>
        <translation>Zelle: Der Scan kann nicht geöffnet werden: %1</translation>
    </message>
    <message>
        <source>Mouse guidance refused: %1</source>
        <translation>Mausführung abgelehnt: %1</translation>
    </message>
    <message>
        <source>Smooth stop: %1</source>
        <translation>Sanfter Stopp: %1</translation>
    </message>
    <message>
        <source>Stop requested by a headset.</source>
        <translation>Stopp von einem Headset angefordert.</translation>
    </message>
    <message>
        <source>%1 takes control.</source>
        <translation>%1 übernimmt die Steuerung.</translation>
    </message>
    <message>
        <source>%1 gives up control.</source>
        <translation>%1 gibt die Steuerung ab.</translation>
    </message>
    <message>
        <source>A headset&apos;s registration was accepted: %1</source>
        <translation>Die Registrierung eines Headsets wurde übernommen: %1</translation>
    </message>
    <message>
        <source>The headset&apos;s world frame was reset: the robot was stopped and the registration is stale; headset input waits for a new accept.</source>
        <translation>Das Weltkoordinatensystem des Headsets wurde zurückgesetzt: Der Roboter wurde angehalten und die Registrierung ist veraltet; Headset-Eingaben warten auf eine neue Bestätigung.</translation>
    </message>
    <message>
        <source>Named poses from %1; Home goes to its &quot;home&quot;.</source>
        <translation>Benannte Posen aus %1; Grundstellung fährt zu dessen „home“.</translation>
    </message>
    <message>
        <source>No SRDF beside %1: Home puts every joint at zero, within its limits.</source>
        <translation>Kein SRDF neben %1: Die Grundstellung setzt jedes Gelenk auf null, innerhalb seiner Grenzen.</translation>
    </message>
    <message>
        <source>%1 has no group state &quot;home&quot;: Home puts every joint at zero, within its limits.</source>
        <translation>%1 hat keinen Gruppenzustand „home“: Die Grundstellung setzt jedes Gelenk auf null, innerhalb seiner Grenzen.</translation>
    </message>
    <message>
        <source>Drift check: %1.</source>
        <translation>Driftprüfung: %1.</translation>
    </message>
    <message>
        <source>Drift check: %1. The robot was stopped and the registration is stale; headset input waits for a new accept.</source>
        <translation>Driftprüfung: %1. Der Roboter wurde angehalten und die Registrierung ist veraltet; Headset-Eingaben warten auf eine neue Bestätigung.</translation>
    </message>
</context>
<context>
    <name>hg::TrajectoriesPanel</name>
    <message>
        <source>Trajectories recorded or opened in this session</source>
        <translation>In dieser Sitzung aufgezeichnete oder geöffnete Bahnen</translation>
    </message>
    <message>
        <source>Record</source>
        <translation>Aufzeichnen</translation>
    </message>
    <message>
        <source>Open…</source>
        <translation>Öffnen…</translation>
    </message>
    <message>
        <source>Save…</source>
        <translation>Speichern…</translation>
    </message>
    <message>
        <source>Open Trajectory</source>
        <translation>Bahn öffnen</translation>
    </message>
    <message>
        <source>Save Trajectory</source>
        <translation>Bahn speichern</translation>
    </message>
    <message>
        <source>Trajectories (*.json)</source>
        <translation>Bahnen (*.json)</translation>
    </message>
    <message>
        <source>Recording needs a connected robot.</source>
        <translation>Zum Aufzeichnen muss ein Roboter verbunden sein.</translation>
    </message>
    <message>
        <source>Recording %1</source>
        <translation>Aufzeichnung %1</translation>
    </message>
    <message>
        <source>Cannot record: %1</source>
        <translation>Aufzeichnung nicht möglich: %1</translation>
    </message>
    <message>
        <source>Recording started.</source>
        <translation>Aufzeichnung gestartet.</translation>
    </message>
    <message>
        <source>Cannot open the trajectory: %1</source>
        <translation>Die Bahn kann nicht geöffnet werden: %1</translation>
    </message>
    <message>
        <source>Cannot save the trajectory: %1</source>
        <translation>Die Bahn kann nicht gespeichert werden: %1</translation>
    </message>
    <message>
        <source>Saved %1.</source>
        <translation>%1 gespeichert.</translation>
    </message>
    <message>
        <source>Stop Recording</source>
        <translation>Aufzeichnung beenden</translation>
    </message>
    <message>
        <source>Unsaved Trajectory</source>
        <translation>Ungespeicherte Bahn</translation>
    </message>
    <message>
        <source>%1 has unsaved changes. Save them?</source>
        <translation>%1 enthält ungespeicherte Änderungen. Möchten Sie sie speichern?</translation>
    </message>
    <message>
        <source>Record the robot&apos;s motion (commanded and measured joints)</source>
        <translation>Die Bewegung des Roboters aufzeichnen (Soll- und Istgelenkwerte)</translation>
    </message>
    <message>
        <source>Undo</source>
        <translation>Rückgängig</translation>
    </message>
    <message>
        <source>Redo</source>
        <translation>Wiederholen</translation>
    </message>
    <message>
        <source>Add Robot Pose</source>
        <translation>Roboterpose hinzufügen</translation>
    </message>
    <message>
        <source>Append the robot&apos;s measured joints as a waypoint, 1 s after the last</source>
        <translation>Die gemessenen Gelenkwerte des Roboters als Wegpunkt anhängen, 1 s nach dem letzten</translation>
    </message>
    <message>
        <source>Delete</source>
        <translation>Löschen</translation>
    </message>
    <message>
        <source>Delete the selected waypoints</source>
        <translation>Die ausgewählten Wegpunkte löschen</translation>
    </message>
    <message>
        <source>Simplify</source>
        <translation>Vereinfachen</translation>
    </message>
    <message>
        <source>Retime</source>
        <translation>Zeiten anpassen</translation>
    </message>
    <message>
        <source>New times within the robot&apos;s joint limits and TCP speed cap (needed before a replay)</source>
        <translation>Neue Zeiten innerhalb der Gelenkgrenzen und der TCP-Geschwindigkeitsgrenze des Roboters (vor dem Abspielen nötig)</translation>
    </message>
    <message>
        <source>Export KRL…</source>
        <translation>KRL exportieren…</translation>
    </message>
    <message>
        <source>Export CSV…</source>
        <translation>CSV exportieren…</translation>
    </message>
    <message>
        <source>Trajectories (*.json *.journal *.csv);;All files (*)</source>
        <translation>Bahnen (*.json *.journal *.csv);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Export KRL Into Folder</source>
        <translation>KRL in Ordner exportieren</translation>
    </message>
    <message>
        <source>Export CSV</source>
        <translation>CSV exportieren</translation>
    </message>
    <message>
        <source>CSV files (*.csv)</source>
        <translation>CSV-Dateien (*.csv)</translation>
    </message>
    <message>
        <source>Edit refused: %1</source>
        <translation>Bearbeitung abgelehnt: %1</translation>
    </message>
    <message>
        <source>Untitled %1</source>
        <translation>Unbenannt %1</translation>
    </message>
    <message>
        <source>Delete works on one contiguous block of waypoints.</source>
        <translation>Löschen wirkt nur auf einen zusammenhängenden Block von Wegpunkten.</translation>
    </message>
    <message>
        <source>Cannot export KRL: %1</source>
        <translation>KRL-Export nicht möglich: %1</translation>
    </message>
    <message>
        <source>Exported KRL program %1 (%2 points) to %3.</source>
        <translation>KRL-Programm %1 (%2 Punkte) nach %3 exportiert.</translation>
    </message>
    <message>
        <source>Cannot export CSV: %1</source>
        <translation>CSV-Export nicht möglich: %1</translation>
    </message>
    <message>
        <source>Exported %1.</source>
        <translation>%1 exportiert.</translation>
    </message>
    <message>
        <source>Recording without autosave: cannot create %1: %2</source>
        <translation>Aufnahme ohne automatische Sicherung: %1 kann nicht angelegt werden: %2</translation>
    </message>
    <message>
        <source>Cannot delete %1: %2</source>
        <translation>%1 kann nicht gelöscht werden: %2</translation>
    </message>
    <message>
        <source>Deleted the recording %1.</source>
        <translation>Aufnahme %1 gelöscht.</translation>
    </message>
    <message>
        <source>Recovered %1 waypoints from %2; save the trajectory to keep it.</source>
        <translation>%1 Wegpunkte aus %2 wiederhergestellt; speichern Sie die Bahn, um sie zu behalten.</translation>
    </message>
    <message>
        <source>Cannot recover: %1</source>
        <translation>Wiederherstellen nicht möglich: %1</translation>
    </message>
    <message>
        <source>Recording %1 · %2 waypoints</source>
        <translation>Aufzeichnung %1 · %2 Wegpunkte</translation>
    </message>
    <message>
        <source>Drop the waypoints the path does not need: each dropped one lies within the tolerance of the path through the others (joint space)</source>
        <translation>Die Wegpunkte entfernen, die die Bahn nicht braucht: Jeder entfernte liegt innerhalb der Toleranz der Bahn durch die übrigen (im Gelenkraum)</translation>
    </message>
    <message>
        <source>How far (joint space) a dropped waypoint may lie from the simplified path</source>
        <translation>Wie weit (im Gelenkraum) ein entfernter Wegpunkt von der vereinfachten Bahn liegen darf</translation>
    </message>
    <message>
        <source>Simplify tolerance:</source>
        <translation>Toleranz beim Vereinfachen:</translation>
    </message>
    <message>
        <source>Recording stopped: %1 waypoints, %2 s (standing still trimmed: %3 s at the start, %4 s at the end).</source>
        <translation>Aufzeichnung beendet: %1 Wegpunkte, %2 s (Stillstand abgeschnitten: %3 s am Anfang, %4 s am Ende).</translation>
    </message>
    <message>
        <source>Recording stopped: %1 waypoints, %2 s.</source>
        <translation>Aufzeichnung beendet: %1 Wegpunkte, %2 s.</translation>
    </message>
    <message>
        <source>Simplified: %1 → %2 waypoints; each dropped one lies within %3° of the path in joint space (the farthest %4°). Undo brings them back.</source>
        <translation>Vereinfacht: %1 → %2 Wegpunkte; jeder entfernte liegt im Gelenkraum innerhalb von %3° der Bahn (der entfernteste %4°). Rückgängig holt sie zurück.</translation>
    </message>
    <message>
        <source>Retimed: %1 s → %2 s, within the joint limits and the TCP speed cap of %3 mm/s. Undo restores the old times.</source>
        <translation>Zeiten angepasst: %1 s → %2 s, innerhalb der Gelenkgrenzen und der TCP-Geschwindigkeitsgrenze von %3 mm/s. Rückgängig stellt die alten Zeiten wieder her.</translation>
    </message>
    <message>
        <source>Exported KRL program %1 (%2 points; %3 dropped that moved no axis more than %4°) to %5.</source>
        <translation>KRL-Programm %1 (%2 Punkte; %3 entfernt, die keine Achse um mehr als %4° bewegten) nach %5 exportiert.</translation>
    </message>
</context>
<context>
    <name>hg::TrajectoryDocument</name>
    <message>
        <source>Untitled</source>
        <translation>Unbenannt</translation>
    </message>
    <message>
        <source>%1%2 — %3 waypoints, %4 s</source>
        <translation>%1%2 — %3 Wegpunkte, %4 s</translation>
    </message>
</context>
<context>
    <name>hg::TrajectoryReplayBar</name>
    <message>
        <source>Timeline: preview a time, or move the paused robot there</source>
        <translation>Zeitleiste: einen Zeitpunkt in der Vorschau zeigen oder den angehaltenen Roboter dorthin fahren</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>Abspielen</translation>
    </message>
    <message>
        <source>Move slowly to the first waypoint, then play after your confirmation</source>
        <translation>Langsam zum ersten Wegpunkt fahren, dann nach Ihrer Bestätigung abspielen</translation>
    </message>
    <message>
        <source>Confirm Start</source>
        <translation>Start bestätigen</translation>
    </message>
    <message>
        <source>The robot is at the first waypoint: play the trajectory from here</source>
        <translation>Der Roboter steht am ersten Wegpunkt: die Bahn von hier aus abspielen</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>◀ Step</source>
        <translation>◀ Schritt</translation>
    </message>
    <message>
        <source>Paused: move to the previous waypoint</source>
        <translation>Angehalten: zum vorherigen Wegpunkt fahren</translation>
    </message>
    <message>
        <source>Step ▶</source>
        <translation>Schritt ▶</translation>
    </message>
    <message>
        <source>Paused: move to the next waypoint</source>
        <translation>Angehalten: zum nächsten Wegpunkt fahren</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>Stopp</translation>
    </message>
    <message>
        <source> %</source>
        <translation> %</translation>
    </message>
    <message>
        <source>Speed override: the share of the trajectory&apos;s own speed</source>
        <translation>Geschwindigkeits-Override: der Anteil an der eigenen Geschwindigkeit der Bahn</translation>
    </message>
    <message>
        <source>Select a trajectory to replay.</source>
        <translation>Wählen Sie eine Bahn zum Abspielen aus.</translation>
    </message>
    <message>
        <source>Cannot replay: %1</source>
        <translation>Abspielen nicht möglich: %1</translation>
    </message>
</context>
<context>
    <name>hg::TrajectoryTableModel</name>
    <message>
        <source>t (s)</source>
        <translation>t (s)</translation>
    </message>
    <message>
        <source>%1 (°)</source>
        <translation>%1 (°)</translation>
    </message>
    <message>
        <source>%1 = %2° is outside its limits %3° … %4°</source>
        <translation>%1 = %2° liegt außerhalb seiner Grenzen %3° … %4°</translation>
    </message>
</context>
<context>
    <name>hg::ViewportSurface</name>
    <message>
        <source>no OpenGL context could be made for the 3D view</source>
        <translation>für die 3D-Ansicht ließ sich kein OpenGL-Kontext anlegen</translation>
    </message>
</context>
<context>
    <name>hg::ViewportWidget</name>
    <message>
        <source>Open a robot model (File → Open Model).</source>
        <translation>Öffnen Sie ein Robotermodell (Datei → Modell öffnen).</translation>
    </message>
    <message>
        <source>Next: open a scan of the cell (File → Open Scan) to register the robot to it, or drag a robot link to guide it with the mouse.</source>
        <translation>Als Nächstes: Öffnen Sie einen Scan der Zelle (Datei → Scan öffnen), um den Roboter daran zu registrieren, oder ziehen Sie ein Roboterglied, um den Roboter mit der Maus zu führen.</translation>
    </message>
    <message>
        <source>The scan is in the headset&apos;s frame, the robot is not placed in it yet. Next: put the cyan seed cube on the robot base in the scan (drag it, or type it in the Registration panel), then press Register Robot to Scan.</source>
        <translation>Der Scan liegt im Koordinatensystem des Headsets, der Roboter ist darin noch nicht platziert. Als Nächstes: Setzen Sie den cyanfarbenen Startwürfel im Scan auf den Roboterfuß (ziehen Sie ihn oder geben Sie die Pose im Fenster „Registrierung“ ein) und klicken Sie dann auf „Roboter am Scan registrieren“.</translation>
    </message>
    <message>
        <source>The robot is referenced to the scan. Drag a link to guide it; record, edit and replay in the Trajectories panel.</source>
        <translation>Der Roboter ist auf den Scan referenziert. Ziehen Sie ein Glied, um ihn zu führen; im Fenster „Bahnen“ können Sie aufzeichnen, bearbeiten und abspielen.</translation>
    </message>
    <message>
        <source>Left drag: rotate · Left drag on the robot or a handle: guide · Right, middle or Shift+left drag: pan · Wheel: zoom to the pointer</source>
        <translation>Ziehen mit links: drehen · Ziehen mit links am Roboter oder an einem Griff: führen · Ziehen mit rechts, Mitte oder Umschalt+links: verschieben · Mausrad: zum Zeiger zoomen</translation>
    </message>
    <message>
        <source>Clearance %1 cm (margin %2 + %3 cm registration)</source>
        <translation>Abstand %1 cm (Reserve %2 + %3 cm Registrierung)</translation>
    </message>
    <message>
        <source>Clearance %1 cm (margin %2 cm)</source>
        <translation>Abstand %1 cm (Reserve %2 cm)</translation>
    </message>
</context>
<context>
    <name>hg::startSession</name>
    <message>
        <source>simulated robot: %1</source>
        <translation>simulierter Roboter: %1</translation>
    </message>
    <message>
        <source>--robot rsi: %1</source>
        <translation>--robot rsi: %1</translation>
    </message>
    <message>
        <source>--scan: %1</source>
        <translation>--scan: %1</translation>
    </message>
    <message>
        <source>Seed placed near the demo robot&apos;s base: Register Robot to Scan places the robot on the scan.</source>
        <translation>Startwürfel am Fuß des Demo-Roboters platziert: „Roboter am Scan registrieren“ setzt den Roboter auf den Scan.</translation>
    </message>
    <message>
        <source>Demo scan unreadable: %1</source>
        <translation>Demo-Scan nicht lesbar: %1</translation>
    </message>
    <message>
        <source>No scan shown: the demo scan %1 does not exist yet</source>
        <translation>Kein Scan angezeigt: der Demo-Scan %1 existiert noch nicht</translation>
    </message>
    <message>
        <source>No seed placed: %1</source>
        <translation>Kein Startwürfel gesetzt: %1</translation>
    </message>
</context>
</TS>
