"""What both the WebGL API (tinygl.gl) and the pipeline (tinygl.pipeline) need, depending on neither:
the WebGL enum values, the render state a draw reads, the fragment built-ins and the render target storage."""
