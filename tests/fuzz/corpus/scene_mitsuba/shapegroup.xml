<scene version="3.0.0">
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
  <shape type="shapegroup" id="g">
    <shape type="rectangle"/>
    <shape type="cube"><transform name="to_world"><translate z="2"/></transform></shape>
  </shape>
  <shape type="instance"><ref id="g"/><transform name="to_world"><translate x="-3"/></transform></shape>
  <shape type="instance"><ref id="g"/><transform name="to_world"><scale x="-1"/><translate x="3"/></transform></shape>
</scene>
