<?xml version="1.0" encoding="UTF-8"?>
<!-- The HandGuide cell file (core/cell/FORMAT.md), opened by `handguide CELLFILE`. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-handguide-cell">
    <comment>HandGuide robot cell</comment>
    <comment xml:lang="de">HandGuide-Roboterzelle</comment>
    <sub-class-of type="application/json"/>
    <glob pattern="*.hgcell"/>
  </mime-type>
</mime-info>
