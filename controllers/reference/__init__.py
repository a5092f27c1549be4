"""Reference sources: controllers that publish the signals other controllers track."""
