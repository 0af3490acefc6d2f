<scene version="3.0.0">
  <emiter type="point"/>
</scene>
