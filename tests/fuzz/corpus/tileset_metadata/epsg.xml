<?xml version="1.0" encoding="utf-8"?>
<ModelMetadata version="1">
	<SRS>EPSG:32650</SRS>
	<SRSOrigin>512000,3456000,0</SRSOrigin>
	<Texture>
		<ColorSource>Visible</ColorSource>
	</Texture>
</ModelMetadata>
