<ModelMetadata><SRS>PROJCS[&quot;WGS 84 / UTM zone 50N&quot;,GEOGCS[&quot;WGS 84&quot;],UNIT[&quot;metre&quot;,1]] &#65;&#x42; &bogus; &</SRS><SRSOrigin>1 2 3</SRSOrigin></ModelMetadata>
