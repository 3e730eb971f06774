// The editor's script (animcurve edit): appended to the view's script in the page the edit
// server serves.
