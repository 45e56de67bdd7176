"""The tabletop world: prop dimensions, scene composition, granular content, table layouts,
move clearance over the props, and offscreen rendering."""
