<Other><SRS>UTM50</SRS></Other>
<ModelMetadata><SRS>UTM50</SRS></Mismatch>