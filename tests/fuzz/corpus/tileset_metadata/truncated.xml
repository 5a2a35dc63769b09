<ModelMetadata>
  <SRS>EPSG:32650</SRS>
  <SRSOrigin>1,2</SRSOrigin>
