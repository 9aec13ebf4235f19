#pragma once
#include <QMainWindow>
namespace dal { QMainWindow* createMainWindow(const QString& scenePath); }
