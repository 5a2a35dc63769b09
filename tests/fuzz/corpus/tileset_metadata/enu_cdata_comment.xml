<?xml version="1.0"?>
<!DOCTYPE ModelMetadata [ <!ENTITY x "y"> ]>
<!-- written by hand -->
<ModelMetadata version='1' a="x>y">
  <SRS><![CDATA[ENU:48.7767,2.2994]]></SRS>
  <SRS>EPSG:4326</SRS>
  <Empty/>
</ModelMetadata>
