<?xml version="1.0" encoding="UTF-8"?>
<!-- The model formats fastshade thumbnails that Debian 12's shared-mime-info (2.2) has no
     type for; installed as share/mime/packages/fastshade.xml, read after
     `update-mime-database PREFIX/share/mime`. The names are those in common use (the IANA
     one for Collada). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="model/x-ply">
    <comment>PLY 3D model</comment>
    <alias type="application/x-ply"/>
    <magic priority="50">
      <match type="string" value="ply\n" offset="0"/>
      <match type="string" value="ply\r\n" offset="0"/>
    </magic>
    <glob pattern="*.ply"/>
  </mime-type>
  <mime-type type="model/vnd.collada+xml">
    <comment>COLLADA 3D model</comment>
    <sub-class-of type="application/xml"/>
    <glob pattern="*.dae"/>
  </mime-type>
  <mime-type type="model/x-fbx">
    <comment>Autodesk FBX 3D model</comment>
    <magic priority="50">
      <match type="string" value="Kaydara FBX Binary" offset="0"/>
    </magic>
    <glob pattern="*.fbx"/>
  </mime-type>
  <mime-type type="model/x-off">
    <comment>OFF 3D model</comment>
    <glob pattern="*.off"/>
  </mime-type>
  <mime-type type="application/x-amf">
    <comment>Additive Manufacturing File</comment>
    <sub-class-of type="application/xml"/>
    <glob pattern="*.amf"/>
  </mime-type>
</mime-info>
