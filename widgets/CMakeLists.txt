# Qt widgets: added with the desktop app.
